<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- ATRON snake of 4 modules lying on the ground (paper Fig. 7b; USSR buildSnake(4)): a diagonal chain
     alternating x-axis and y-axis modules. Built-in sweeps move it; the bundled snake controller
     passes a token from the head down the chain over IR, and every module logs it. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <robot name="snake" controller="snake">
    <module name="s0" cell="0 0 0" behaviour="sweep 90 4" controller="snake head=1" labels="body head"/>
    <module name="s1" cell="1 -1 0" behaviour="sweep 90 4" labels="body"/>
    <module name="s2" cell="2 -2 0" behaviour="sweep 90 4" labels="body"/>
    <module name="s3" cell="3 -3 0" behaviour="sweep 90 4" labels="body tail"/>
  </robot>
</ussr>
