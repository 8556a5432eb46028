<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- The 4-module ATRON snake (snake.xml) lying over three low steps: its chain runs down the
     staircase, one module on each tread and the tail on the ground, and its built-in sweeps wriggle
     it there. Not a robot of the paper; the terrain demonstration of docs/robots.md. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <!-- steps of 12 mm rising from the tail (s3, cell 3 -3 0) towards the head (s0, cell 0 0 0), one
       lattice neighbour distance (0.08 sqrt 2 = 0.1131 m) deep each, the first one's front edge half
       way between s3 and s2. The robot rests on the top step; the chain then settles onto the
       treads. -->
  <terrain>
    <steps name="steps" position="0.2 -0.2 0" yaw_deg="135" count="3" rise="0.012" run="0.1131" width="0.3"/>
  </terrain>
  <robot name="snake" controller="snake">
    <module name="s0" cell="0 0 0" behaviour="sweep 90 4" controller="snake head=1" labels="body head"/>
    <module name="s1" cell="1 -1 0" behaviour="sweep 90 4" labels="body"/>
    <module name="s2" cell="2 -2 0" behaviour="sweep 90 4" labels="body"/>
    <module name="s3" cell="3 -3 0" behaviour="sweep 90 4" labels="body tail"/>
  </robot>
</ussr>
