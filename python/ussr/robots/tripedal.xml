<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- ATRON tripedal of 7 modules (Christensen, Schultz, Stoy 2013, Sect. 6.2, Fig. 7d). A body module
     with three stepping legs of two modules each (a hip with a horizontal axis across the body, a foot
     hanging below and outside it): two legs in front and one behind on the left, since a lattice hip
     whose foot swings forwards and back cannot sit on the centre line. The three feet form a tripod
     around the centre of mass. See docs/robots.md. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <robot name="tripedal">
    <module name="body"      cell="0 0 2"  labels="body"/>
    <module name="hip_fl"    cell="1 1 2"  labels="leg hip front left"/>
    <module name="hip_fr"    cell="1 -1 2" labels="leg hip front right"/>
    <module name="hip_back"  cell="-1 1 2" labels="leg hip back left"/>
    <module name="foot_fl"   cell="1 2 1"  labels="foot front left"/>
    <module name="foot_fr"   cell="1 -2 1" labels="foot front right"/>
    <module name="foot_back" cell="-1 2 1" labels="foot back left"/>
  </robot>
</ussr>
