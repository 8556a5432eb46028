<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- ATRON quadruped of 8 modules (Christensen, Schultz, Stoy 2013, Sect. 6.1, Fig. 5a): four
     vertical-axis body modules (hips and a top bridge, disabled in the paper's experiment) and four
     horizontal-axis legs whose outer hemispheres touch the ground. See docs/robots.md. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <!-- every module runs the bundled walker controller: the body holds its home angle, each leg
       makes one full turn per period (the paper's LeftRotate / RightRotate actions). Loaded legs
       turn at about 43 deg/s, so a turn takes about 8.4 s: the period is 9 s, not the paper's 7. -->
  <robot name="quadruped" controller="walker action=home period_ms=9000">
    <!-- body -->
    <module name="hip_front" cell="1 0 3" labels="body"/>
    <module name="hip_back"  cell="1 2 3" labels="body"/>
    <module name="bridge"    cell="1 1 4" labels="body"/>
    <module name="head"      cell="0 0 4" labels="body"/>
    <!-- legs -->
    <module name="leg_fl" cell="0 0 2" labels="leg" controller="walker action=left period_ms=9000"/>
    <module name="leg_fr" cell="2 0 2" labels="leg" controller="walker action=right period_ms=9000"/>
    <module name="leg_bl" cell="0 2 2" labels="leg" controller="walker action=left period_ms=9000"/>
    <module name="leg_br" cell="2 2 2" labels="leg" controller="walker action=right period_ms=9000"/>
  </robot>
</ussr>
