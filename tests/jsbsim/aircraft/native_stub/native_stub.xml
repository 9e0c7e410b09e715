<?xml version="1.0"?>
<!-- Stub airframe for the native-model cross-check: arbitrary but non-trivial geometry, mass
     (offset CG, product of inertia, point mass, fuel), two offset engines with tilted thrust and
     an aerodynamic model on all six axes reading alpha, beta, rates, Mach, a deflection and an
     icing-like factor. Not an aircraft: only for comparing the two implementations. -->
<fdm_config name="native_stub" version="2.0" release="ALPHA">
  <fileheader>
    <author>icerisk</author>
    <description>Native model cross-check stub</description>
  </fileheader>
  <metrics>
    <wingarea unit="FT2">1000</wingarea>
    <wingspan unit="FT">100</wingspan>
    <chord unit="FT">11</chord>
    <htailarea unit="FT2">0</htailarea>
    <htailarm unit="FT">0</htailarm>
    <vtailarea unit="FT2">0</vtailarea>
    <vtailarm unit="FT">0</vtailarm>
    <location name="AERORP" unit="IN"><x>640</x><y>0</y><z>8</z></location>
  </metrics>
  <mass_balance>
    <ixx unit="SLUG*FT2">400000</ixx>
    <iyy unit="SLUG*FT2">900000</iyy>
    <izz unit="SLUG*FT2">1200000</izz>
    <ixz unit="SLUG*FT2">30000</ixz>
    <emptywt unit="LBS">90000</emptywt>
    <location name="CG" unit="IN"><x>620</x><y>0</y><z>-12</z></location>
    <pointmass name="payload">
      <weight unit="LBS">10000</weight>
      <location unit="IN"><x>560</x><y>0</y><z>0</z></location>
    </pointmass>
  </mass_balance>
  <ground_reactions>
    <contact type="STRUCTURE" name="POINT">
      <location unit="IN"><x>620</x><y>0</y><z>-100</z></location>
      <static_friction>0.8</static_friction>
      <dynamic_friction>0.5</dynamic_friction>
      <spring_coeff unit="LBS/FT">100000</spring_coeff>
      <damping_coeff unit="LBS/FT/SEC">20000</damping_coeff>
    </contact>
  </ground_reactions>
  <propulsion>
    <engine file="stub_turbine">
      <feed>0</feed>
      <thruster file="stub_direct">
        <location unit="IN"><x>600</x><y>-180</y><z>-60</z></location>
        <orient unit="DEG"><roll>0</roll><pitch>2.5</pitch><yaw>1.0</yaw></orient>
      </thruster>
    </engine>
    <engine file="stub_turbine">
      <feed>0</feed>
      <thruster file="stub_direct">
        <location unit="IN"><x>600</x><y>180</y><z>-60</z></location>
        <orient unit="DEG"><roll>0</roll><pitch>2.5</pitch><yaw>-1.0</yaw></orient>
      </thruster>
    </engine>
    <tank type="FUEL">
      <location unit="IN"><x>630</x><y>0</y><z>-20</z></location>
      <capacity unit="LBS">30000</capacity>
      <contents unit="LBS">20000</contents>
    </tank>
  </propulsion>
  <flight_control name="inputs">
    <property value="0">stub/elevator-rad</property>
    <property value="0">stub/eta</property>
  </flight_control>
  <aerodynamics>
    <function name="stub/ice-factor">
      <sum><v>1</v><product><v>-1.5</v><p>stub/eta</p></product></sum>
    </function>
    <axis name="LIFT">
      <function name="stub/CL-alpha">
        <product>
          <p>aero/qbar-psf</p><p>metrics/Sw-sqft</p><p>stub/ice-factor</p>
          <table>
            <independentVar lookup="row">aero/alpha-rad</independentVar>
            <independentVar lookup="column">velocities/mach</independentVar>
            <tableData>
                      0.2    0.6
              -0.20  -0.90  -0.95
               0.00   0.20   0.22
               0.15   1.10   1.15
               0.25   1.00   0.95
               0.40   0.70   0.65
            </tableData>
          </table>
        </product>
      </function>
      <function name="stub/CL-q">
        <product><p>aero/qbar-psf</p><p>metrics/Sw-sqft</p><p>aero/ci2vel</p>
          <p>velocities/q-aero-rad_sec</p><v>5.0</v></product>
      </function>
      <function name="stub/CL-adot">
        <product><p>aero/qbar-psf</p><p>metrics/Sw-sqft</p><p>aero/ci2vel</p>
          <p>aero/alphadot-rad_sec</p><v>3.0</v></product>
      </function>
      <function name="stub/CL-de">
        <product><p>aero/qbar-psf</p><p>metrics/Sw-sqft</p><p>stub/elevator-rad</p><v>0.35</v></product>
      </function>
    </axis>
    <axis name="DRAG">
      <function name="stub/CD">
        <product><p>aero/qbar-psf</p><p>metrics/Sw-sqft</p>
          <sum><v>0.02</v><product><v>0.5</v><p>aero/alpha-rad</p><p>aero/alpha-rad</p></product>
            <product><v>0.3</v><abs><p>aero/beta-rad</p></abs></product></sum></product>
      </function>
    </axis>
    <axis name="SIDE">
      <function name="stub/CY-beta">
        <product><p>aero/qbar-psf</p><p>metrics/Sw-sqft</p><p>aero/beta-rad</p><v>-0.9</v></product>
      </function>
    </axis>
    <axis name="ROLL">
      <function name="stub/Cl">
        <product><p>aero/qbar-psf</p><p>metrics/Sw-sqft</p><p>metrics/bw-ft</p>
          <sum><product><v>-0.2</v><p>aero/beta-rad</p></product>
            <product><v>-0.4</v><p>aero/bi2vel</p><p>velocities/p-aero-rad_sec</p></product>
            <product><v>0.1</v><p>aero/bi2vel</p><p>velocities/r-aero-rad_sec</p></product></sum></product>
      </function>
    </axis>
    <axis name="PITCH">
      <function name="stub/Cm">
        <product><p>aero/qbar-psf</p><p>metrics/Sw-sqft</p><p>metrics/cbarw-ft</p>
          <sum><v>0.05</v>
            <product><v>-1.2</v><p>aero/alpha-rad</p><p>stub/ice-factor</p></product>
            <product><v>-20</v><p>aero/ci2vel</p><p>velocities/q-aero-rad_sec</p></product>
            <product><v>-1.4</v><p>stub/elevator-rad</p></product></sum></product>
      </function>
    </axis>
    <axis name="YAW">
      <function name="stub/Cn">
        <product><p>aero/qbar-psf</p><p>metrics/Sw-sqft</p><p>metrics/bw-ft</p>
          <sum><product><v>0.15</v><p>aero/beta-rad</p></product>
            <product><v>-0.3</v><p>aero/bi2vel</p><p>velocities/r-aero-rad_sec</p></product></sum></product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
