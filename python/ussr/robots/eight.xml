<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- USSR's eight-to-car: seven ATRON modules lying flat in a figure eight reconfigure themselves, with
     gravity, into a four-wheeled car (eight-car.xml) and drive away. Every module runs the bundled
     eight2car controller: the same 25-step script (three quarter turns of m1, ...), sequenced by a
     step counter passed on over IR (reconfig.h); it takes about 165 s, as the quarter turns lift or
     drag neighbours. USSR's layout (EightToCarSimulation, CORRECT_CAR_WHEELS) turned into our z-up
     frame, on the lattice shifted by (1 1 0) so that its cells are sites of our lattice. The wheels
     m2..m5 then drive: m2 and m4 one way, m3 and m5 the other, as they face opposite ways. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="200" seed="1"/>
  <robot name="eight" controller="eight2car">
    <module name="m0" cell="1 1 0" orientation="NS_BROKEN" labels="chassis"/>
    <module name="m1" cell="2 0 0" orientation="EW" labels="chassis"/>
    <module name="m2" cell="2 2 0" orientation="EW" controller="eight2car drive=1" labels="wheel"/>
    <module name="m3" cell="3 1 0" orientation="NS_BROKEN" controller="eight2car drive=-1" labels="wheel"/>
    <module name="m4" cell="4 0 0" orientation="WE" controller="eight2car drive=1" labels="wheel"/>
    <module name="m5" cell="4 2 0" orientation="WE" controller="eight2car drive=-1" labels="wheel"/>
    <module name="m6" cell="5 1 0" orientation="NS_BROKEN" labels="chassis"/>
  </robot>
</ussr>
