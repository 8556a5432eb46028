<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- ATRON millipede-3 of 15 joint-limited modules for gait-table learning (Christensen, Schultz,
     Stoy 2013, Sect. 6.4, Fig. 11: "three leg pairs, 15 modules"). The millipede of Sect. 6.8 with 3 leg
     pairs, as ussr.generators builds it (five modules per pair: a spine module, and on each side a hip
     across the body with a foot hanging below and outside it), made of "ATRON limited" modules (each
     centre joint turns at most 90 degrees either side of its initial angle). The initial pose, which the
     gait table's set-points (-60 .. 60 degrees) are relative to, is the lattice pose with the feet down
     (every joint at 0). See docs/robots.md. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <robot name="millipede-3">
    <module name="spine_0" type="ATRON limited" cell="0 0 2" joint_deg="0" labels="body spine pair0"/>
    <module name="hip_0_l" type="ATRON limited" cell="1 1 2" joint_deg="0" labels="leg hip left pair0"/>
    <module name="hip_0_r" type="ATRON limited" cell="1 -1 2" joint_deg="0" labels="leg hip right pair0"/>
    <module name="foot_0_l" type="ATRON limited" cell="1 2 1" joint_deg="0" labels="foot left pair0"/>
    <module name="foot_0_r" type="ATRON limited" cell="1 -2 1" joint_deg="0" labels="foot right pair0"/>
    <module name="spine_1" type="ATRON limited" cell="2 0 2" joint_deg="0" labels="body spine pair1"/>
    <module name="hip_1_l" type="ATRON limited" cell="3 1 2" joint_deg="0" labels="leg hip left pair1"/>
    <module name="hip_1_r" type="ATRON limited" cell="3 -1 2" joint_deg="0" labels="leg hip right pair1"/>
    <module name="foot_1_l" type="ATRON limited" cell="3 2 1" joint_deg="0" labels="foot left pair1"/>
    <module name="foot_1_r" type="ATRON limited" cell="3 -2 1" joint_deg="0" labels="foot right pair1"/>
    <module name="spine_2" type="ATRON limited" cell="4 0 2" joint_deg="0" labels="body spine pair2"/>
    <module name="hip_2_l" type="ATRON limited" cell="5 1 2" joint_deg="0" labels="leg hip left pair2"/>
    <module name="hip_2_r" type="ATRON limited" cell="5 -1 2" joint_deg="0" labels="leg hip right pair2"/>
    <module name="foot_2_l" type="ATRON limited" cell="5 2 1" joint_deg="0" labels="foot left pair2"/>
    <module name="foot_2_r" type="ATRON limited" cell="5 -2 1" joint_deg="0" labels="foot right pair2"/>
  </robot>
</ussr>
