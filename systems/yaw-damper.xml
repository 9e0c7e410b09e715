<?xml version="1.0"?>
<!--
  Yaw damper of the normal (fly-by-wire) law of the transport747: always on while the normal law
  is engaged, as on the 747, whose -100/-200 fly with both yaw dampers (upper and lower rudder)
  engaged; the loss of a yaw damper is an abnormal condition with its own procedure
  (/work/shared/reference/iced-stall-and-lateral.md).

  Series damper: its rudder demand fcs/yd/rudder-cmd-deg is added to the pedal command in
  actuators.xml (rudder trailing edge left positive = nose left).
    demand = washout(K_r r - K_beta beta), clipped to +-fcs/yd/param/authority-deg  (deg)
    washout(s) = s / (s + 1/T_wo), T_wo = 3 s  (r: sensed body yaw rate, deg/s; beta: sensed
    sideslip, deg)
  A positive yaw rate (nose right) gives positive rudder (trailing edge left, nose-left moment:
  Cn_dr < 0), which damps the Dutch roll. The sideslip term (positive beta = wind from the
  right) adds directional stiffness (Cn_dr * (-K_beta) > 0 adds to Cn_beta), which the ice
  takes away (Twin Otter all-iced K_Cn_beta -2.963: 11 % of Cn_beta is left at eta 0.3). The
  washout on both terms lets a steady turn rate and a steady sideslip through: the rolling
  moment of a one-sided elevator jam is then still held by the dihedral effect of a steady
  sideslip (unwashed sideslip feedback drives it to zero and the aircraft rolls off).
  Gains: K_r 2.0 deg per deg/s, K_beta 2.0 deg per deg, authority 6 deg ("a few degrees" of
  rudder, as a 747 yaw damper) [I, tuned].

  Tuning target: MIL-F-8785C level 1, class III, categories B/C: Dutch roll zeta >= 0.08,
  zeta * wn >= 0.15 rad/s, wn >= 0.4 rad/s, at the study point (3000 m, 120 m/s, flaps 10,
  564,032 lbf) clean and iced (eta 0.1, 0.2, 0.3, all-iced K set); measured closed loop by
  harness.dutch_roll (rudder-doublet response, log-decrement fit); gains and results in
  docs/fbw-law.md.

  Engagement: active while fcs/fbw/engaged = 1 and the autopilot is off (fcs/ap/engaged = 0): the
  autopilot has its own yaw damper and sideslip feedback on fcs/ap/rudder-cmd-norm
  (autopilot.xml), so the two never act on the rudder at once.
  Fault channel (fault/yaw-damper/..., declared in interface.xml): mode 0 none, 1 failed (off:
  no rudder demand) from t >= fault/yaw-damper/onset-s on.
  The washout runs in every frame, so it has tracked its input when the damper engages.
-->
<system name="yaw-damper">
  <property value="2.0">fcs/yd/param/yaw-rate-k-deg_per_deg_s</property>
  <property value="2.0">fcs/yd/param/sideslip-k-deg_per_deg</property>
  <property value="6.0">fcs/yd/param/authority-deg</property>

  <channel name="yaw damper">
    <fcs_function name="fcs/yd/yaw-rate-term-deg">
      <description>K_r times the sensed body yaw rate (deg of rudder)</description>
      <function>
        <product>
          <property>fcs/yd/param/yaw-rate-k-deg_per_deg_s</property>
          <property>sensors/r-deg_sec</property>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="fcs/yd/sideslip-term-deg">
      <description>K_beta times the sensed sideslip (deg of rudder)</description>
      <function>
        <product>
          <property>fcs/yd/param/sideslip-k-deg_per_deg</property>
          <property>sensors/beta-deg</property>
        </product>
      </function>
    </fcs_function>
    <summer name="fcs/yd/feedback-deg">
      <description>K_r r - K_beta beta (deg of rudder), before the washout</description>
      <input>fcs/yd/yaw-rate-term-deg</input>
      <input>-fcs/yd/sideslip-term-deg</input>
    </summer>
    <washout_filter name="fcs/yd/feedback-washout-deg">
      <description>the feedback through the washout, T_wo = 3 s (c1 = 1/T_wo) (deg)</description>
      <input>fcs/yd/feedback-deg</input>
      <c1>0.3333333333333333</c1>
    </washout_filter>
    <fcs_function name="fcs/yd/rudder-demand-deg">
      <description>washed-out feedback clipped to the authority (deg of rudder)</description>
      <function>
        <max>
          <product><value>-1</value><property>fcs/yd/param/authority-deg</property></product>
          <min>
            <property>fcs/yd/param/authority-deg</property>
            <property>fcs/yd/feedback-washout-deg</property>
          </min>
        </max>
      </function>
    </fcs_function>
    <switch name="fcs/yd/rudder-cmd-deg">
      <description>demand while the normal law is engaged, the autopilot off and the damper not
        failed; 0 otherwise</description>
      <default value="0"/>
      <test logic="AND" value="fcs/yd/rudder-demand-deg">
        fcs/fbw/engaged GE 0.5
        fcs/ap/engaged LT 0.5
        <test logic="OR">
          fault/yaw-damper/mode NE 1
          simulation/sim-time-sec LT fault/yaw-damper/onset-s
        </test>
      </test>
    </switch>
  </channel>
</system>
