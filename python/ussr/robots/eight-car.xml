<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- The car that eight.xml reconfigures into: wheels m2..m5 on the ground, two axles m1 (with m3, m4)
     and m6 (with m2, m5), joined by m0 on top. The poses are the lattice's (0.08 m cells, quarter turns);
     its six latches are those the script predicts: the eight's, minus the eight it opens, plus the six
     it closes (one of which, m4:6 - m3:5, it opens again). Positions and rotations, since several
     modules end turned a quarter about their own axis, which no named orientation gives. -->
<ussr version="1">
  <world ground="concrete"/>
  <robot name="car" rest="none">
    <module name="m0" labels="chassis" position="0 0 0.216" rotation="0.6532815 -0.2705981 0.6532815 -0.2705981" joint_deg="0"/>
    <module name="m1" labels="chassis" position="0.08 0 0.136" rotation="0.0000000 0.3826834 0.9238795 0.0000000" joint_deg="-180"/>
    <module name="m2" labels="wheel" position="-0.08 -0.08 0.056" rotation="0.2705981 -0.2705981 -0.6532815 -0.6532815" joint_deg="0"/>
    <module name="m3" labels="wheel" position="0.08 0.08 0.056" rotation="0.6532815 0.6532815 0.2705981 -0.2705981" joint_deg="0"/>
    <module name="m4" labels="wheel" position="0.08 -0.08 0.056" rotation="0.2705981 -0.2705981 0.6532815 0.6532815" joint_deg="0"/>
    <module name="m5" labels="wheel" position="-0.08 0.08 0.056" rotation="0.6532815 0.6532815 -0.2705981 0.2705981" joint_deg="0"/>
    <module name="m6" labels="chassis" position="-0.08 0 0.136" rotation="0.0000000 0.9238795 -0.3826834 0.0000000" joint_deg="90"/>
  </robot>
</ussr>
