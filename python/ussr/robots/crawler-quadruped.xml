<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- The crawler (crawler.xml) after its self-reconfiguration into a quadrupedal (Christensen, Schultz,
     Stoy 2013, Sect. 6.6, Fig. 14): the cells of quadrupedal.xml, but hip_back's joint stands at -90
     degrees and the back legs are the crawler's, turned a quarter turn about the vertical with it, so
     they hang from other connectors than in quadrupedal.xml (their frames are EW turned 90 degrees about
     the x axis; written as positions and rotations). See docs/robots.md. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <robot name="crawler-quadruped" rest="ground">
    <!-- body -->
    <module name="hip_front" cell="1 0 3" labels="body hip front"/>
    <module name="hip_back"  cell="1 2 3" joint_deg="-90" labels="body hip back"/>
    <module name="bridge"    cell="1 1 4" labels="body"/>
    <module name="head"      cell="0 0 4" labels="body head"/>
    <!-- legs -->
    <module name="leg_fl" cell="0 0 2" labels="leg front left"/>
    <module name="leg_fr" cell="2 0 2" labels="leg front right"/>
    <module name="leg_bl" position="0 0.16 0.16"    rotation="-0.270598 0.653281 -0.270598 0.653281" labels="leg back left"/>
    <module name="leg_br" position="0.16 0.16 0.16" rotation="-0.270598 0.653281 -0.270598 0.653281" labels="leg back right"/>
  </robot>
</ussr>
