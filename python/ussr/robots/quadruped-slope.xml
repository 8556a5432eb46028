<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- The 8-module ATRON quadruped (quadruped.xml) set down on a 10 degree wooden slope that rises
     along +y, its direction of travel, with a plateau at the top: it walks uphill with its
     controllers. Not a robot of the paper; the terrain demonstration of docs/robots.md. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <!-- the slope's foot is 0.3 m behind the robot; 1.2 m long, its top edge is 0.212 m high. The
       robot rests on it level and tips onto it in its first tenth of a second. -->
  <terrain material="wood">
    <slope name="slope" position="0.08 -0.3 0" yaw_deg="90" length="1.2" width="0.6" angle_deg="10"/>
    <box name="plateau" position="0.08 1.1 0.10579" size="0.6 0.4 0.21159"/>
  </terrain>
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
