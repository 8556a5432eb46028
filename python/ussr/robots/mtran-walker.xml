<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- M-TRAN III four-legged walker of 8 modules (paper Sect. 6.5; Fig. 12 is not in the text, so the
     shape is designed from the name and the module count): a spine of four modules end to end along x
     and four legs, two on each side. The legs sit on the side faces of the female south blocks of
     the first and third spine modules (cells 1 and 5), so front and back pairs are 0.26 m apart and
     each leg's male end face latches onto a female side face; the spine latches end to end. Each leg
     has a hip joint (joint 0, at the spine) and a knee joint (joint 1), both about axes along x, so a
     leg swings up and down beside the body; hips down lift the spine off the ground and a gait
     alternates the diagonal pairs. The robot starts lying flat with every joint straight, which is
     how M-TRAN modules sit on the lattice, and stands on its spine and legs whatever the joints hold.
     Its spine runs the bundled gait controller (a wave of 45 degrees down the spine every 2 s; the
     legs, whose joints turn about x, hold): it inches forward (+x) at about 6 cm/s. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <robot name="mtran-walker">
    <module name="spine0" type="MTRAN" cell="0 0 0" orientation="+x+y" labels="spine front" controller="gait a0=45 a1=45 p0=0 p1=0.8333 period_ms=2000"/>
    <module name="spine1" type="MTRAN" cell="2 0 0" orientation="+x+y" labels="spine" controller="gait a0=45 a1=45 p0=0.6667 p1=0.5 period_ms=2000"/>
    <module name="spine2" type="MTRAN" cell="4 0 0" orientation="+x+y" labels="spine" controller="gait a0=45 a1=45 p0=0.3333 p1=0.1667 period_ms=2000"/>
    <module name="spine3" type="MTRAN" cell="6 0 0" orientation="+x+y" labels="spine back" controller="gait a0=45 a1=45 p0=0 p1=0.8333 period_ms=2000"/>
    <module name="leg_fl" type="MTRAN" cell="1 1 0"  orientation="+y-x" labels="leg front left"/>
    <module name="leg_fr" type="MTRAN" cell="1 -1 0" orientation="-y+x" labels="leg front right"/>
    <module name="leg_bl" type="MTRAN" cell="5 1 0"  orientation="+y-x" labels="leg back left"/>
    <module name="leg_br" type="MTRAN" cell="5 -1 0" orientation="-y+x" labels="leg back right"/>
  </robot>
</ussr>
