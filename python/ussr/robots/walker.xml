<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- ATRON walker of 12 modules (Christensen, Schultz, Stoy 2013, Sect. 6.2, Fig. 7g; the largest robot of
     Fig. 7): a spine of three modules along x, four stepping legs of two modules each (a hip with a
     horizontal axis across the body, a foot hanging below and outside it) and a head on top of the front
     end. Each hip is latched to two spine modules; the middle spine module lets the front and rear leg
     pairs roll against each other. The robot stands on its four feet. Its hips run the bundled walker controller (a full turn every
     7 s, left hips one way, right hips the other), so it walks forward; the learning experiments replace
     it with the learner. See docs/robots.md. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <robot name="walker">
    <!-- spine, rear to front -->
    <module name="spine_0" cell="0 0 2" labels="body spine"/>
    <module name="spine_1" cell="2 0 2" labels="body spine"/>
    <module name="spine_2" cell="4 0 2" labels="body spine"/>
    <module name="head"    cell="5 0 3" labels="body head"/>
    <!-- legs: hips, then feet -->
    <module name="hip_bl" cell="1 1 2"  labels="leg hip back left" controller="walker action=left"/>
    <module name="hip_br" cell="1 -1 2" labels="leg hip back right" controller="walker action=right"/>
    <module name="hip_fl" cell="3 1 2"  labels="leg hip front left" controller="walker action=left"/>
    <module name="hip_fr" cell="3 -1 2" labels="leg hip front right" controller="walker action=right"/>
    <module name="foot_bl" cell="1 2 1"  labels="foot back left"/>
    <module name="foot_br" cell="1 -2 1" labels="foot back right"/>
    <module name="foot_fl" cell="3 2 1"  labels="foot front left"/>
    <module name="foot_fr" cell="3 -2 1" labels="foot front right"/>
  </robot>
</ussr>
