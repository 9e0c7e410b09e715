<?xml version="1.0"?>
<!--
  Stub airframe for component tests of systems/autopilot.xml: trivial mass, no aerodynamics.
  The autopilot reads only the stub inputs, which the test holds or steps, so it runs open loop
  and its outputs have closed forms.
-->
<fdm_config name="fcs_autopilot_stub" version="2.0" release="ALPHA">
 <fileheader>
  <author>icerisk</author>
  <description>Massive point body without aerodynamics, loading only the autopilot</description>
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
 <system file="stub-autopilot-inputs"/>
 <system file="autopilot"/>
 <aerodynamics/>
</fdm_config>
