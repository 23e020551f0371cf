<edges>
  <edge id="in" from="A" to="B" numLanes="2" speed="30"/>
  <edge id="ramp" from="R" to="B" numLanes="1" speed="25"/>
  <edge id="merge" from="B" to="C" numLanes="3" speed="30"/>
  <edge id="out" from="C" to="D" numLanes="2" speed="30"/>
</edges>
