<?xml version='1.0' encoding='UTF-8'?>
<!-- aeroassist_ros: PlotJuggler layout of a graph run bag (File > Load layout, then
     File > Load data > bag_0.mcap). Series are TOPIC/FIELD of the aeroassist_msgs types;
     SI units and radians, as on the wire. -->
<root>
 <tabbed_widget name="Main Window" parent="main_window">
  <Tab tab_name="trajectory" containers="1">
   <Container>
    <DockSplitter orientation="-" sizes="0.500;0.500" count="2">
     <DockSplitter orientation="|" sizes="0.500;0.500" count="2">
      <DockArea name="altitude h [m]">
       <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
        <range top="1" left="0" bottom="0" right="1"/>
        <limitY/>
        <curve name="/state/flight/altitude" color="#1f77b4"/>
       </plot>
      </DockArea>
      <DockArea name="speed V [m/s]">
       <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
        <range top="1" left="0" bottom="0" right="1"/>
        <limitY/>
        <curve name="/state/flight/speed" color="#1f77b4"/>
       </plot>
      </DockArea>
     </DockSplitter>
     <DockArea name="inclination change Δi [rad]">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range top="1" left="0" bottom="0" right="1"/>
       <limitY/>
       <curve name="/state/flight/inclination_change" color="#1f77b4"/>
      </plot>
     </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <Tab tab_name="attitude and controls" containers="1">
   <Container>
    <DockSplitter orientation="-" sizes="0.500;0.500" count="2">
     <DockSplitter orientation="|" sizes="0.500;0.500" count="2">
      <DockArea name="angle of attack α [rad]">
       <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
        <range top="1" left="0" bottom="0" right="1"/>
        <limitY/>
        <curve name="/state/flight/angle_of_attack" color="#1f77b4"/>
        <curve name="/guidance/commands/angle_of_attack" color="#d62728"/>
       </plot>
      </DockArea>
      <DockArea name="bank angle σ [rad]">
       <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
        <range top="1" left="0" bottom="0" right="1"/>
        <limitY/>
        <curve name="/state/flight/bank_angle" color="#1f77b4"/>
        <curve name="/guidance/commands/bank_angle" color="#d62728"/>
       </plot>
      </DockArea>
     </DockSplitter>
     <DockSplitter orientation="|" sizes="0.500;0.500" count="2">
      <DockArea name="thrust T [N]">
       <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
        <range top="1" left="0" bottom="0" right="1"/>
        <limitY/>
        <curve name="/controls/thrust" color="#1f77b4"/>
        <curve name="/guidance/commands/thrust" color="#d62728"/>
       </plot>
      </DockArea>
      <DockArea name="control surfaces δe, δa, δr [rad]">
       <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
        <range top="1" left="0" bottom="0" right="1"/>
        <limitY/>
        <curve name="/controls/elevator" color="#1f77b4"/>
        <curve name="/controls/aileron" color="#d62728"/>
        <curve name="/controls/rudder" color="#2ca02c"/>
       </plot>
      </DockArea>
     </DockSplitter>
    </DockSplitter>
   </Container>
  </Tab>
  <Tab tab_name="heating" containers="1">
   <Container>
    <DockSplitter orientation="-" sizes="0.500;0.500" count="2">
     <DockArea name="heat rate [W/m^2] and its limit">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range top="1" left="0" bottom="0" right="1"/>
       <limitY/>
       <curve name="/state/flight/heat_rate" color="#1f77b4"/>
       <curve name="/state/flight/heat_rate_limit" color="#d62728"/>
      </plot>
     </DockArea>
     <DockArea name="wall temperature [K] and its limit">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range top="1" left="0" bottom="0" right="1"/>
       <limitY/>
       <curve name="/state/flight/wall_temperature" color="#1f77b4"/>
       <curve name="/state/flight/wall_temperature_limit" color="#d62728"/>
      </plot>
     </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <currentTabIndex index="0"/>
 </tabbed_widget>
 <use_relative_time_offset enabled="1"/>
 <Plugins>
  <plugin ID="DataLoad MCAP">
   <parameters clamp_large_arrays="true" max_array_size="500" use_timestamp="false" selected_topics="/controls;/guidance/commands;/state/flight"/>
  </plugin>
  <plugin ID="DataLoad ROS2 bags">
   <use_header_stamp value="false"/>
   <discard_large_arrays value="true"/>
   <max_array_size value="500"/>
   <boolean_strings_to_number value="true"/>
   <remove_suffix_from_strings value="true"/>
   <selected_topics value="/controls;/guidance/commands;/state/flight"/>
  </plugin>
 </Plugins>
 <previouslyLoaded_Datafiles/>
 <customMathEquations/>
 <snippets/>
</root>
