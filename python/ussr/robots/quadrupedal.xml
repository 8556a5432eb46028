<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- ATRON quadrupedal of 8 modules (Christensen, Schultz, Stoy 2013, Sect. 6.2, Fig. 7e; the same robot
     as the eight-module quadrupedal of Sect. 6.1 and 6.3): the shape of quadruped.xml, with no
     controllers, so that all eight modules are free to learn. Two vertical-axis hips with a top bridge
     and a head; each hip carries two horizontal-axis legs whose outer hemispheres touch the ground. It
     is also the target of the crawler's self-reconfiguration (crawler.xml). See docs/robots.md. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <robot name="quadrupedal">
    <!-- body -->
    <module name="hip_front" cell="1 0 3" labels="body hip front"/>
    <module name="hip_back"  cell="1 2 3" labels="body hip back"/>
    <module name="bridge"    cell="1 1 4" labels="body"/>
    <module name="head"      cell="0 0 4" labels="body head"/>
    <!-- legs -->
    <module name="leg_fl" cell="0 0 2" labels="leg front left"/>
    <module name="leg_fr" cell="2 0 2" labels="leg front right"/>
    <module name="leg_bl" cell="0 2 2" labels="leg back left"/>
    <module name="leg_br" cell="2 2 2" labels="leg back right"/>
  </robot>
</ussr>
