<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- ATRON bipedal of 6 modules (Christensen, Schultz, Stoy 2013, Sect. 6.2, Fig. 7c). Two legs of two
     modules each: a hip with a horizontal axis across the body and a foot hanging below and outside it,
     so that turning the hip swings the foot forwards, up, back and down (a stepping leg). Two feet cannot
     stand, so the body carries a tail foot behind as the third support; turning the body swings that
     tail sideways. The hips face +x. No controllers: experiments give them. See docs/robots.md. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <robot name="bipedal">
    <module name="body"       cell="0 0 2"  labels="body"/>
    <module name="hip_left"   cell="1 1 2"  labels="leg hip left"/>
    <module name="hip_right"  cell="1 -1 2" labels="leg hip right"/>
    <module name="foot_left"  cell="1 2 1"  labels="foot left"/>
    <module name="foot_right" cell="1 -2 1" labels="foot right"/>
    <module name="tail"       cell="-1 0 1" labels="tail"/>
  </robot>
</ussr>
