<nodes>
  <node id="A" x="0" y="0"/>
  <node id="R" x="704.5576741" y="-52.0944533"/>
  <node id="B" x="1000" y="0"/>
  <node id="C" x="1250" y="0"/>
  <node id="D" x="2450" y="0"/>
</nodes>
