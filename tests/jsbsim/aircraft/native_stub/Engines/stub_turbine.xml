<?xml version="1.0"?>
<!-- Stub turbofan for the native-model cross-check (values are arbitrary, not an engine). -->
<turbine_engine name="stub_turbine">
  <milthrust unit="LBS"> 20000.0 </milthrust>
  <bypassratio> 4.0 </bypassratio>
  <tsfc> 0.6 </tsfc>
  <bleed> 0.02 </bleed>
  <idlen1> 25.0 </idlen1>
  <idlen2> 55.0 </idlen2>
  <maxn1> 100.0 </maxn1>
  <maxn2> 100.0 </maxn2>
  <augmented> 0 </augmented>
  <injected> 0 </injected>
  <function name="N1SpoolUp"><value> 10.0 </value></function>
  <function name="N1SpoolDown"><value> 15.0 </value></function>
  <function name="N2SpoolUp"><value> 6.0 </value></function>
  <function name="N2SpoolDown"><value> 9.0 </value></function>
  <function name="IdleThrust">
    <table>
      <independentVar lookup="row">velocities/mach</independentVar>
      <independentVar lookup="column">atmosphere/density-altitude</independentVar>
      <tableData>
               0       20000   40000
        0.0   0.050   0.030   0.015
        0.5   0.030   0.015   0.000
        1.0   0.000   0.000   0.000
      </tableData>
    </table>
  </function>
  <function name="MilThrust">
    <table>
      <independentVar lookup="row">velocities/mach</independentVar>
      <independentVar lookup="column">atmosphere/density-altitude</independentVar>
      <tableData>
               0       20000   40000
        0.0   1.000   0.600   0.330
        0.5   0.850   0.520   0.290
        1.0   0.800   0.500   0.280
      </tableData>
    </table>
  </function>
</turbine_engine>
