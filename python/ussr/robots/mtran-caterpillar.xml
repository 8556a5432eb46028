<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- M-TRAN III caterpillar of 6 modules (paper Sect. 6.5; Fig. 12 is not in the text, so the shape is
     designed from the name and the module count): a chain lying flat along x, every module oriented
     +x+y (USSR's ORI2, the layout of USSR's M-TRAN snake samples), each female south end face latched
     to the next module's male north end face. All twelve joint axes are horizontal and parallel
     (along y), so the chain bends only up and down: a wave of joint angles running along it lifts
     blocks off the ground and sets them down further on, the way a caterpillar crawls. Lying on all
     its blocks, it stands whatever the joints hold.
     Its modules run the bundled gait controller: a wave of 20 degrees, a sixth of a period
     apart from module to module, every 3 s, which crawls forward (+x) at about 5 cm/s. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <robot name="mtran-caterpillar">
    <module name="c0" type="MTRAN" cell="0 0 0"  orientation="+x+y" labels="head" controller="gait a0=20 a1=20 p0=0 p1=0 period_ms=3000"/>
    <module name="c1" type="MTRAN" cell="2 0 0"  orientation="+x+y" labels="body" controller="gait a0=20 a1=20 p0=0.8333 p1=0.8333 period_ms=3000"/>
    <module name="c2" type="MTRAN" cell="4 0 0"  orientation="+x+y" labels="body" controller="gait a0=20 a1=20 p0=0.6667 p1=0.6667 period_ms=3000"/>
    <module name="c3" type="MTRAN" cell="6 0 0"  orientation="+x+y" labels="body" controller="gait a0=20 a1=20 p0=0.5 p1=0.5 period_ms=3000"/>
    <module name="c4" type="MTRAN" cell="8 0 0"  orientation="+x+y" labels="body" controller="gait a0=20 a1=20 p0=0.3333 p1=0.3333 period_ms=3000"/>
    <module name="c5" type="MTRAN" cell="10 0 0" orientation="+x+y" labels="tail" controller="gait a0=20 a1=20 p0=0.1667 p1=0.1667 period_ms=3000"/>
  </robot>
</ussr>
