<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- ATRON quadrupedal that loses a lower limb (Christensen, Schultz, Stoy 2013, Sect. 6.7, Fig. 16 and
     18): the gait-table quadrupedal of quadruped-limited.xml. After 1000 learning iterations module m4,
     the front left leg leg_fl (label "lost"), disconnects: its male connector 4 opens its latch with
     hip_front's connector 7, the only latch it has, and the leg drops off; the seven other modules go on
     learning (35 gait-table entries). See docs/robots.md. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <robot name="quadruped-limb-loss">
    <!-- body -->
    <module name="hip_front" type="ATRON limited" cell="1 0 3" joint_deg="0" labels="body hip front m0"/>
    <module name="hip_back"  type="ATRON limited" cell="1 2 3" joint_deg="0" labels="body hip back m1"/>
    <module name="bridge"    type="ATRON limited" cell="1 1 4" joint_deg="0" labels="body m2"/>
    <module name="head"      type="ATRON limited" cell="0 0 4" joint_deg="0" labels="body head m3"/>
    <!-- legs -->
    <module name="leg_fl"    type="ATRON limited" cell="0 0 2" joint_deg="0" labels="leg front left m4 lost"/>
    <module name="leg_fr"    type="ATRON limited" cell="2 0 2" joint_deg="0" labels="leg front right m5"/>
    <module name="leg_bl"    type="ATRON limited" cell="0 2 2" joint_deg="0" labels="leg back left m6"/>
    <module name="leg_br"    type="ATRON limited" cell="2 2 2" joint_deg="0" labels="leg back right m7"/>
  </robot>
</ussr>
