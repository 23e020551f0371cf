<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-22 05:42:48 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/tmp/exp/cosim/cosim_p30_q2600/sumo/net.nod.xml"/>
        <edge-files value="/tmp/exp/cosim/cosim_p30_q2600/sumo/net.edg.xml"/>
        <connection-files value="/tmp/exp/cosim/cosim_p30_q2600/sumo/net.con.xml"/>
    </input>

    <output>
        <output-file value="/tmp/exp/cosim/cosim_p30_q2600/sumo/net.net.xml"/>
    </output>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

</configuration>
-->

<net version="1.9" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,52.09" convBoundary="0.00,0.00,2450.00,52.09" origBoundary="0.00,-52.09,2450.00,0.00" projParameter="!"/>

    <edge id=":B_0" function="internal">
        <lane id=":B_0_0" index="0" speed="27.50" length="3.28" shape="962.23,43.81 963.19,43.97 963.85,44.06 964.51,44.09 965.48,44.09"/>
    </edge>
    <edge id=":B_1" function="internal">
        <lane id=":B_1_0" index="0" speed="30.00" length="3.28" shape="962.20,47.29 965.48,47.29"/>
        <lane id=":B_1_1" index="1" speed="30.00" length="3.28" shape="962.20,50.49 965.48,50.49"/>
    </edge>
    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="30.00" length="8.00" shape="1246.00,47.29 1254.00,47.29"/>
        <lane id=":C_0_1" index="1" speed="30.00" length="8.00" shape="1246.00,50.49 1254.00,50.49"/>
    </edge>

    <edge id="in" from="A" to="B" priority="-1">
        <lane id="in_0" index="0" speed="30.00" length="962.20" shape="0.00,47.29 962.20,47.29"/>
        <lane id="in_1" index="1" speed="30.00" length="962.20" shape="0.00,50.49 962.20,50.49"/>
    </edge>
    <edge id="merge" from="B" to="C" priority="-1">
        <lane id="merge_0" index="0" speed="30.00" length="280.52" acceleration="1" shape="965.48,44.09 1246.00,44.09"/>
        <lane id="merge_1" index="1" speed="30.00" length="280.52" shape="965.48,47.29 1246.00,47.29"/>
        <lane id="merge_2" index="2" speed="30.00" length="280.52" shape="965.48,50.49 1246.00,50.49"/>
    </edge>
    <edge id="out" from="C" to="D" priority="-1">
        <lane id="out_0" index="0" speed="30.00" length="1196.00" shape="1254.00,47.29 2450.00,47.29"/>
        <lane id="out_1" index="1" speed="30.00" length="1196.00" shape="1254.00,50.49 2450.00,50.49"/>
    </edge>
    <edge id="ramp" from="R" to="B" priority="-1">
        <lane id="ramp_0" index="0" speed="25.00" length="261.36" shape="704.84,-1.58 962.23,43.81"/>
    </edge>

    <junction id="A" type="dead_end" x="0.00" y="52.09" incLanes="" intLanes="" shape="0.00,52.09 0.00,45.69"/>
    <junction id="B" type="priority" x="1000.00" y="52.09" incLanes="ramp_0 in_0 in_1" intLanes=":B_0_0 :B_1_0 :B_1_1" shape="965.48,52.09 965.48,42.49 964.37,42.48 963.99,42.46 963.60,42.42 963.13,42.34 962.51,42.23 961.95,45.39 962.20,45.69 962.20,52.09">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="C" type="priority" x="1250.00" y="52.09" incLanes="merge_0 merge_1 merge_2" intLanes=":C_0_0 :C_0_1" shape="1254.00,52.09 1254.00,45.69 1250.97,44.86 1249.03,43.32 1247.79,42.73 1246.00,42.49 1246.00,52.09">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="D" type="dead_end" x="2450.00" y="52.09" incLanes="out_0 out_1" intLanes="" shape="2450.00,45.69 2450.00,52.09"/>
    <junction id="R" type="dead_end" x="704.56" y="0.00" incLanes="" intLanes="" shape="704.56,0.00 705.11,-3.15"/>

    <connection from="in" to="merge" fromLane="0" toLane="1" via=":B_1_0" dir="s" state="M"/>
    <connection from="in" to="merge" fromLane="1" toLane="2" via=":B_1_1" dir="s" state="M"/>
    <connection from="merge" to="out" fromLane="1" toLane="0" via=":C_0_0" dir="s" state="M"/>
    <connection from="merge" to="out" fromLane="2" toLane="1" via=":C_0_1" dir="s" state="M"/>
    <connection from="ramp" to="merge" fromLane="0" toLane="0" via=":B_0_0" dir="s" state="M"/>

    <connection from=":B_0" to="merge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B_1" to="merge" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":B_1" to="merge" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":C_0" to="out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_0" to="out" fromLane="1" toLane="1" dir="s" state="M"/>

</net>
