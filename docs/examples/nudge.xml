<ussr>
  <!-- two latched ATRON neighbours lying on the ground: a asks, b turns (docs/controllers.md) -->
  <run duration="7"/>
  <robot>
    <module name="a" cell="0 0 0" controller="nudge.c leader=1"/>
    <module name="b" cell="1 1 0" controller="nudge.c"/>
  </robot>
</ussr>
