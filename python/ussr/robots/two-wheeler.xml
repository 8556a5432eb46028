<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- ATRON two-wheeler of 3 modules (paper Sect. 6.2-6.3, Fig. 7a; USSR buildCar(2)): a driver with a
     rubber-ring wheel on each side of its south hemisphere. The driver drags behind as a third contact. -->
<ussr version="1">
  <world ground="concrete"/>
  <run duration="20" seed="1"/>
  <!-- the bundled car controller: wheels rotate continuously, the driver holds -->
  <robot name="two-wheeler">
    <module name="driver" cell="0 0 0" labels="driver" controller="car speed=0"/>
    <module name="wheel_left"  type="ATRON rubberRing" cell="1 1 0" orientation="NS" labels="wheel" controller="car speed=1"/>
    <module name="wheel_right" type="ATRON rubberRing" cell="1 -1 0" orientation="SN" labels="wheel" controller="car speed=-1"/>
  </robot>
</ussr>
