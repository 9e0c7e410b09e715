<?xml version="1.0"?>
<!--
  Stub airframe for component tests of systems/sensors.xml: trivial mass, no aerodynamics, no
  propulsion, no ground contact; one external body-axis force. It flies ballistically, so alpha,
  airspeed and theta vary smoothly (gravity turns the velocity vector, an initial pitch rate
  turns the body), the external force gives a normal load factor, and the fault channels can be
  compared frame by frame with their equations.
-->
<fdm_config name="fcs_sensors_stub" version="2.0" release="ALPHA">
 <fileheader>
  <author>icerisk</author>
  <description>Massive point body without aerodynamics, loading only the sensors system</description>
 </fileheader>
 <metrics>
  <wingarea unit="FT2"> 1.0 </wingarea>
  <wingspan unit="FT"> 1.0 </wingspan>
  <chord unit="FT"> 1.0 </chord>
  <location name="AERORP" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
 </metrics>
 <mass_balance>
  <ixx unit="SLUG*FT2"> 1000 </ixx>
  <iyy unit="SLUG*FT2"> 1000 </iyy>
  <izz unit="SLUG*FT2"> 1000 </izz>
  <emptywt unit="LBS"> 1000 </emptywt>
  <location name="CG" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
 </mass_balance>
 <ground_reactions/>
 <!-- a body-axis upward force (set by the test) gives the accelerometer a non-zero reading -->
 <external_reactions>
  <force name="lift" frame="BODY">
   <location unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
   <direction> <x> 0 </x> <y> 0 </y> <z> -1 </z> </direction>
  </force>
 </external_reactions>
 <system file="stub-fault-inputs"/>
 <system file="sensors"/>
 <aerodynamics/>
</fdm_config>
