<?xml version="1.0"?>
<!--
  Pratt & Whitney JT9D-3 class high-bypass turbofan for the transport747 (Boeing 747-100/200 class).

  Sources (see ../transport747.xml <fileheader> and docs/aircraft.md):
    static thrust 43,500 lbf per engine [V]; at 10,000 ft the available thrust is about 0.69-0.70
    of static, about 30,000 lbf [T] (transport-747.md, "Engines"). The bypass ratio (5) and the
    thrust-specific fuel consumption are public JT9D-3 figures of the class [I].

  Only documented FGTurbine (JSBSim 1.3) features are used, so an independent model reproduces
  the engine exactly:
    idle = milthrust * IdleThrust(M, h_rho)
    mil  = (milthrust - idle) * MilThrust(M, h_rho)
    N2   moves towards idlen2 + throttle * (maxn2 - idlen2) at N2SpoolUp / N2SpoolDown (%/s)
    N2norm = (N2 - idlen2) / (maxn2 - idlen2);  thrust = (idle + mil * N2norm^2) * (1 - bleed)
  The tables are built so that the full-throttle thrust fraction of sea-level static thrust is
    L(M, sigma) = sigma^0.75 * (1 - 0.45 M + 0.25 M^2)       [I, high-bypass lapse]
  with sigma the density ratio at the density altitude h_rho; hence
  MilThrust = (L - IdleThrust) / (1 - IdleThrust). L = 0.707 at 10,000 ft / Mach 0.3 and 0.695 at
  the study point (3000 m, Mach 0.365), matching the ~0.70 reference figure.
  IdleThrust = max(0, 0.055 sigma^0.75 - 0.06 M) [I]: about 2,400 lbf per engine static at sea level,
  falling to zero with ram drag at speed.
  Spool rates [I]: about 7 s from idle to full thrust (5.7 %N2/s up) and 5 s back (8 %N2/s down),
  typical of a 1970 high-bypass engine; N1 follows with the same rates.
-->
<turbine_engine name="JT9D-3">
  <milthrust unit="LBS"> 43500.0 </milthrust>
  <bypassratio> 5.0 </bypassratio>
  <tsfc> 0.60 </tsfc>
  <bleed> 0.0 </bleed>
  <idlen1> 25.0 </idlen1>
  <idlen2> 60.0 </idlen2>
  <maxn1> 100.0 </maxn1>
  <maxn2> 100.0 </maxn2>
  <augmented> 0 </augmented>
  <injected> 0 </injected>

  <function name="N1SpoolUp">
    <description>N1 acceleration (%/s) [I]</description>
    <value> 10.7 </value>
  </function>
  <function name="N1SpoolDown">
    <description>N1 deceleration (%/s) [I]</description>
    <value> 15.0 </value>
  </function>
  <function name="N2SpoolUp">
    <description>N2 acceleration (%/s): idle to full in about 7 s [I]</description>
    <value> 5.7 </value>
  </function>
  <function name="N2SpoolDown">
    <description>N2 deceleration (%/s): full to idle in about 5 s [I]</description>
    <value> 8.0 </value>
  </function>

  <function name="IdleThrust">
    <description>Idle thrust / milthrust vs Mach (rows) and density altitude ft (columns) [I]</description>
    <table>
      <independentVar lookup="row">velocities/mach</independentVar>
      <independentVar lookup="column">atmosphere/density-altitude</independentVar>
      <tableData>
                0       10000   20000   30000   40000   50000
        0.0    0.0550  0.0438  0.0343  0.0263  0.0192  0.0134
        0.2    0.0430  0.0318  0.0223  0.0143  0.0072  0.0014
        0.4    0.0310  0.0198  0.0103  0.0023  0.0000  0.0000
        0.6    0.0190  0.0078  0.0000  0.0000  0.0000  0.0000
        0.8    0.0070  0.0000  0.0000  0.0000  0.0000  0.0000
        0.9    0.0010  0.0000  0.0000  0.0000  0.0000  0.0000
      </tableData>
    </table>
  </function>

  <function name="MilThrust">
    <description>Full-throttle factor (L - idle)/(1 - idle) vs Mach and density altitude ft [I, see header]</description>
    <table>
      <independentVar lookup="row">velocities/mach</independentVar>
      <independentVar lookup="column">atmosphere/density-altitude</independentVar>
      <tableData>
                0       10000   20000   30000   40000   50000
        0.0    1.0000  0.7873  0.6103  0.4643  0.3367  0.2334
        0.2    0.9164  0.7241  0.5640  0.4320  0.3166  0.2231
        0.4    0.8555  0.6787  0.5315  0.4100  0.3005  0.2096
        0.6    0.8165  0.6505  0.5114  0.3923  0.2866  0.1998
        0.8    0.7986  0.6373  0.4989  0.3827  0.2796  0.1950
        0.9    0.7973  0.6353  0.4973  0.3815  0.2787  0.1944
      </tableData>
    </table>
  </function>
</turbine_engine>
