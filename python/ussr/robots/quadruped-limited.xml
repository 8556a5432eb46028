<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- ATRON quadrupedal of 8 joint-limited modules for gait-table learning (Christensen, Schultz, Stoy
     2013, Sect. 6.4, Fig. 11): the shape of quadrupedal.xml with "ATRON limited" modules (each centre
     joint turns at most 90 degrees either side of its initial angle). The initial pose, which the gait
     table's set-points (-60 .. 60 degrees) are relative to, is the lattice pose (every joint at 0). The
     labels m0 .. m7 are the gait-table columns of Fig. 18 (the module order). See docs/robots.md. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <robot name="quadruped-limited">
    <!-- body -->
    <module name="hip_front" type="ATRON limited" cell="1 0 3" joint_deg="0" labels="body hip front m0"/>
    <module name="hip_back"  type="ATRON limited" cell="1 2 3" joint_deg="0" labels="body hip back m1"/>
    <module name="bridge"    type="ATRON limited" cell="1 1 4" joint_deg="0" labels="body m2"/>
    <module name="head"      type="ATRON limited" cell="0 0 4" joint_deg="0" labels="body head m3"/>
    <!-- legs -->
    <module name="leg_fl"    type="ATRON limited" cell="0 0 2" joint_deg="0" labels="leg front left m4"/>
    <module name="leg_fr"    type="ATRON limited" cell="2 0 2" joint_deg="0" labels="leg front right m5"/>
    <module name="leg_bl"    type="ATRON limited" cell="0 2 2" joint_deg="0" labels="leg back left m6"/>
    <module name="leg_br"    type="ATRON limited" cell="2 2 2" joint_deg="0" labels="leg back right m7"/>
  </robot>
</ussr>
