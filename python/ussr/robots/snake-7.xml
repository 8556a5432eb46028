<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- ATRON snake of 7 joint-limited modules for gait-table learning (Christensen, Schultz, Stoy 2013,
     Sect. 6.4, Fig. 11): the chain of snake.xml (USSR buildSnake) three modules longer, lying on the
     ground, alternating x-axis and y-axis modules. "ATRON limited": each centre joint turns at most 90
     degrees either side of its initial angle; the initial pose, which the gait table's set-points
     (-60 .. 60 degrees) are relative to, is the straight chain (every joint at 0). See docs/robots.md. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <robot name="snake-7">
    <module name="s0" type="ATRON limited" cell="0 0 0"   joint_deg="0" labels="body head"/>
    <module name="s1" type="ATRON limited" cell="1 -1 0"  joint_deg="0" labels="body"/>
    <module name="s2" type="ATRON limited" cell="2 -2 0"  joint_deg="0" labels="body"/>
    <module name="s3" type="ATRON limited" cell="3 -3 0"  joint_deg="0" labels="body"/>
    <module name="s4" type="ATRON limited" cell="4 -4 0"  joint_deg="0" labels="body"/>
    <module name="s5" type="ATRON limited" cell="5 -5 0"  joint_deg="0" labels="body"/>
    <module name="s6" type="ATRON limited" cell="6 -6 0"  joint_deg="0" labels="body tail"/>
  </robot>
</ussr>
