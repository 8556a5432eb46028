<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- M-TRAN III mini walker of 4 modules (paper Sect. 6.5; its Fig. 12 is not in the text, so the shape
     is designed from the name and the module count). A cross lying flat on the M-TRAN lattice: a spine
     of two modules end to end along x (spine0's female south block is the hub) and two legs, one on
     each side face of the hub, along +y and -y. Each leg's male end face latches onto a female side
     face of the hub; spine0's female end face takes spine1's male end. All joints start straight.
     Why it can walk: every arm can lift and lower its outer block (the legs about x, the spine about
     y), and the hub joints swing whole arms, so the four arms can be lifted and set down in turn;
     lying on four arms it stands whatever the joints hold.
     Its modules run the bundled gait controller (60-degree sine waves every 3 s, neighbouring arms
     half a period apart, each module's second joint a quarter behind its first): about 3 cm/s. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <robot name="mtran-mini-walker">
    <module name="spine0" type="MTRAN" cell="0 0 0" orientation="+x+y" labels="spine hub" controller="gait a0=60 a1=60 p0=0 p1=0.25 period_ms=3000"/>
    <module name="spine1" type="MTRAN" cell="2 0 0" orientation="+x+y" labels="spine tail" controller="gait a0=60 a1=60 p0=0.5 p1=0.75 period_ms=3000"/>
    <module name="leg_left"  type="MTRAN" cell="1 1 0"  orientation="+y-x" labels="leg" controller="gait a0=60 a1=60 p0=0 p1=0.25 period_ms=3000"/>
    <module name="leg_right" type="MTRAN" cell="1 -1 0" orientation="-y+x" labels="leg" controller="gait a0=60 a1=60 p0=0.5 p1=0.75 period_ms=3000"/>
  </robot>
</ussr>
