<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- ATRON crawler of 8 modules (Christensen, Schultz, Stoy 2013, Sect. 6.2, Fig. 7f, and the starting robot
     of the self-reconfiguration experiment, Sect. 6.6, Fig. 14). The body and front legs of the
     quadrupedal (quadrupedal.xml), with the back hip turned a quarter turn so that the back legs lie
     along the body's centre line. The front legs pull; the back legs, latched to the front half
     through leg_br, make the body a rigid frame that drags.

     Self-reconfiguration into the quadrupedal (the result is crawler-quadruped.xml):
       1. open the three latches between leg_br and the front half (each is opened by its male connector, named first):
          hip_front:4 - leg_br:7, leg_br:4 - leg_fl:7 and leg_br:6 - leg_fr:3;
       2. hip_back turns its joint from 0 to -90 degrees: its lower hemisphere, with leg_br and leg_bl,
          turns a quarter turn about the vertical, moving leg_br from cell (1 1 2) to (2 2 2) and leg_bl
          from (1 3 2) to (0 2 2), the cells of the quadrupedal's back legs;
       3. no latch closes: the moved legs touch only hip_back.
     Until step 1 the loop through leg_br locks the joints of hip_front, hip_back, bridge and leg_br. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <robot name="crawler">
    <!-- body -->
    <module name="hip_front" cell="1 0 3" labels="body hip front"/>
    <module name="hip_back"  cell="1 2 3" labels="body hip back"/>
    <module name="bridge"    cell="1 1 4" labels="body"/>
    <module name="head"      cell="0 0 4" labels="body head"/>
    <!-- legs: the front pair across the body, the back pair along it -->
    <module name="leg_fl" cell="0 0 2" labels="leg front left"/>
    <module name="leg_fr" cell="2 0 2" labels="leg front right"/>
    <module name="leg_bl" cell="1 3 2" labels="leg back"/>
    <module name="leg_br" cell="1 1 2" labels="leg back middle"/>
  </robot>
</ussr>
