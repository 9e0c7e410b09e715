<?xml version="1.0"?>
<!--
  Icing of the transport747: severity eta(t) and the icing factor K of every aerodynamic term.

  Icing factor method (Bragg et al., AIAA 2000-0360): each iced term is the clean term times
  (1 + icing/eta * icing/k/<term>), the product being formed in transport747.xml.

  eta(t) (NASA/UIUC simplified model, as in the seed paper):
    eta = 0                                          for t <  t0
    eta = eta_final (t - t0) / (tmax - t0)           for t0 <= t < tmax
    eta = eta_final                                  for t >= tmax
  With t0 == tmax the ramp is a step at t0 (the ramp branch is never selected; its denominator is
  bounded below by 1e-6 s so no frame divides by zero).

  K sets (icing/shape: 0 all iced, 1 tail iced, 2 wing iced): the NASA Twin Otter factors of the
  UIUC Smart Icing Systems data set (/work/shared/reference/icing-pilot-risk.md), the only
  complete public table; the K of a 747 are not published. Blank entries of the tail and wing
  sets (lateral terms) are 0. Choices of this model where the table has no entry:
    CL_ih, Cm_ih (stabilizer): the elevator factor of the same set (same tail surface);
    Cl_de_left/right (roll of a one-sided elevator, from its tail lift): the CL_de factor;
    Cm_stall (pitch-break shape, the non-linear part of Cm vs alpha): the Cm_alpha factor, as the
    stall shape of the lift is part of the CL_alpha term and takes its factor;
    CL_de/Cm_de, Cl_da: the one published factor applies to each side's term.
  Terms with no published factor (CL_0, CL_flap, CL_alphadot, CD_flap, CD_gear, CD_stall, CD_beta,
  CD_de, CY_p, CY_r, Cl_r, Cm_0, Cm_flap, Cm_alphadot, Cn_p, Cn_da_*) still carry a
  factor property, declared here with K = 0: a study may write its own value after each reset.
  The stall AOA loss per unit eta (icing/k-alpha-stall-deg) is declared in interface.xml. The
  CL_alpha factor scales the whole wing-body lift (CL_0, CL_flap, CL_alpha: about the zero-lift
  line) with the severity icing/eta-lift = min(eta, icing/eta-lift-tested) (see
  transport747.xml aero/lift-ice-factor).

  The K of a set are constants: the "icing factors" channel runs (JSBSim channel attribute
  execute) only in a frame where icing/shape differs from the set selected last,
  icing/shape-selected. A reset restores that declared property to -1, so the first frame after
  each reset (JSBSim's run_ic) selects the set of the run.
-->
<system name="icing">
  <channel name="severity">
    <fcs_function name="icing/ramp-fraction">
      <description>(t - t0)/(tmax - t0) clamped to [0, 1]; denominator at least 1e-6 s</description>
      <function>
        <max>
          <value>0.0</value>
          <min>
            <value>1.0</value>
            <quotient>
              <difference>
                <property>simulation/sim-time-sec</property>
                <property>icing/t0-s</property>
              </difference>
              <max>
                <value>1.0e-6</value>
                <difference>
                  <property>icing/tmax-s</property>
                  <property>icing/t0-s</property>
                </difference>
              </max>
            </quotient>
          </min>
        </max>
      </function>
    </fcs_function>
    <fcs_function name="icing/eta-ramp">
      <function>
        <product>
          <property>icing/eta-final</property>
          <property>icing/ramp-fraction</property>
        </product>
      </function>
    </fcs_function>
    <switch name="icing/eta-now">
      <default value="icing/eta-ramp"/>
      <test value="icing/eta-final">
        simulation/sim-time-sec GE icing/tmax-s
      </test>
      <output>icing/eta</output>
    </switch>
    <fcs_function name="icing/eta-lift">
      <description>severity of the lift-curve slope loss: min(eta, icing/eta-lift-tested)</description>
      <function>
        <min>
          <property>icing/eta</property>
          <property>icing/eta-lift-tested</property>
        </min>
      </function>
    </fcs_function>
    <fcs_function name="icing/k-select">
      <description>1 when icing/shape is not the set selected last (the K are then selected)</description>
      <function>
        <ifthen>
          <eq>
            <property>icing/shape</property>
            <property>icing/shape-selected</property>
          </eq>
          <value>0</value>
          <value>1</value>
        </ifthen>
      </function>
    </fcs_function>
  </channel>

  <!-- Severity up to which the Twin Otter lift-slope factor is applied (its tested eta); beyond it
       the iced lift slope is held and the lift loss grows through the earlier stall only
       (transport747.xml aero/lift-ice-factor, docs/aircraft.md). A study may raise it to 0.4 to
       extrapolate the slope loss linearly. -->
  <property value="0.0675"> icing/eta-lift-tested </property>
  <property value="0.0"> icing/k/CL_0 </property>
  <property value="0.0"> icing/k/CL_flap </property>
  <property value="0.0"> icing/k/CL_alphadot </property>
  <property value="0.0"> icing/k/CD_flap </property>
  <property value="0.0"> icing/k/CD_gear </property>
  <property value="0.0"> icing/k/CD_stall </property>
  <property value="0.0"> icing/k/CD_beta </property>
  <property value="0.0"> icing/k/CD_de </property>
  <property value="0.0"> icing/k/CY_p </property>
  <property value="0.0"> icing/k/CY_r </property>
  <property value="0.0"> icing/k/Cl_r </property>
  <property value="0.0"> icing/k/Cm_0 </property>
  <property value="0.0"> icing/k/Cm_flap </property>
  <property value="0.0"> icing/k/Cm_alphadot </property>
  <property value="0.0"> icing/k/Cn_p </property>
  <property value="0.0"> icing/k/Cn_da_left </property>
  <property value="0.0"> icing/k/Cn_da_right </property>
  <property value="-1"> icing/shape-selected </property>
  <property value="0"> icing/k-select </property>
  <channel name="icing factors" execute="icing/k-select">
    <fcs_function name="icing/k/CL_alpha">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.481
            1    -0.366
            2    -0.833
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/CL_de_left">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.407
            1    -1.056
            2    -0.340
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/CL_de_right">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.407
            1    -1.056
            2    -0.340
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/CL_ih">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.407
            1    -1.056
            2    -0.340
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/CL_q">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -0.207
            1    -0.207
            2    -0.207
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/CD_0">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0     6.527
            1     1.588
            2     2.644
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/CD_alpha">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -0.143
            1    -0.045
            2    -0.032
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/CD_alpha2">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.598
            1    -0.584
            2    -0.137
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/CY_beta">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -2.963
            1     0.000
            2     0.000
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/CY_dr">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.185
            1     0.000
            2     0.000
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cl_beta">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.481
            1     0.000
            2     0.000
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cl_p">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.481
            1     0.000
            2     0.000
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cl_da_left">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.481
            1     0.000
            2     0.000
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cl_da_right">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.481
            1     0.000
            2     0.000
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cl_dr">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.185
            1     0.000
            2     0.000
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cl_de_left">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.407
            1    -1.056
            2    -0.340
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cl_de_right">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.407
            1    -1.056
            2    -0.340
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cm_alpha">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.467
            1    -0.532
            2    -0.283
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cm_stall">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.467
            1    -0.532
            2    -0.283
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cm_de_left">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.481
            1    -1.248
            2    -0.265
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cm_de_right">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.481
            1    -1.248
            2    -0.265
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cm_ih">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.481
            1    -1.248
            2    -0.265
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cm_q">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -0.519
            1    -0.519
            2    -0.519
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cn_beta">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -2.963
            1     0.000
            2     0.000
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cn_r">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -0.889
            1     0.000
            2     0.000
          </tableData>
        </table>
      </function>
    </fcs_function>
    <fcs_function name="icing/k/Cn_dr">
      <function>
        <table>
          <independentVar lookup="row">icing/shape</independentVar>
          <tableData>
            0    -1.185
            1     0.000
            2     0.000
          </tableData>
        </table>
      </function>
    </fcs_function>
    <pure_gain name="icing/shape-selected">
      <description>the set just selected</description>
      <input>icing/shape</input>
      <gain>1</gain>
    </pure_gain>
  </channel>
</system>
