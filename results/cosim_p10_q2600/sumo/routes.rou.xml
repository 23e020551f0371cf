<routes>
  <vType id="human" carFollowModel="Krauss" accel="2.6" decel="4.5" emergencyDecel="4.5" sigma="0.5" tau="1" minGap="2.5" length="5" speedFactor="1" speedDev="0.1" lcAssertive="1"/>
  <vType id="cav" accel="3" decel="3" emergencyDecel="3" sigma="0" tau="1" minGap="2.5" length="5" maxSpeed="60" speedFactor="1" speedDev="0" color="1,0,0"/>
  <route id="main" edges="in merge out"/>
  <route id="onramp" edges="ramp merge out"/>
  <flow id="h" type="human" route="main" begin="0" end="1200" probability="0.65" departLane="random" departSpeed="max" departPos="base"/>
  <flow id="cav" type="cav" route="main" begin="0" end="1200" probability="0.07222222222" departLane="random" departSpeed="max" departPos="base"/>
  <flow id="r" type="human" route="onramp" begin="0" end="1200" probability="0.1388888889" departLane="0" departSpeed="max" departPos="base"/>
</routes>
