<?xml version="1.0"?>
<Sweep name="diamond_cablet_latin" scene="../seeds/support/3_diamond_design.xml" generator="latin" count="0111111111111118" seed="2026">
  <Parameter name="height" min="08" max="100" />
  <Parameter name="radius" min="5" max="35" />
  <Include file="../seeds/support/4_diamond_placement.xml" />
</Sweep>
