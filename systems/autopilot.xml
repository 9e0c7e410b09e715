<?xml version="1.0"?>
<!--
  Baseline PID tracker of the transport747 (seed paper section 5.2, case 1): it tracks the
  commanded true airspeed fcs/ap/airspeed-cmd-mps with the autothrottle, the commanded pitch
  attitude fcs/ap/theta-cmd-deg through the column input of the fly-by-wire law, and the commanded
  bank angle fcs/ap/phi-cmd-deg with the ailerons, with a yaw damper and sideslip feedback on the
  rudder for turn coordination. Engaged by fcs/ap/engaged (1); off (0) for the pilot-in-the-loop
  runs. While disengaged every integrator is reset, the column, wheel and pedal outputs are 0 and
  the throttle output follows the lever position, so engagement is bumpless from a trim.
  Execution: the tracking channels (autothrottle PI, pitch, bank, yaw) run only while
  fcs/ap/channels-running is non-zero (JSBSim channel attribute execute): in the frames where
  the autopilot is engaged and in the one frame after it is disengaged, which resets their
  integrators and sets the column, wheel and pedal outputs to 0. A disengaged autopilot, as in
  every pilot-in-the-loop run, then costs only its "autopilot engagement" and "autopilot
  throttle output" channels. The yaw-rate washout runs in every frame, so it has tracked the
  yaw rate when the autopilot engages.
  Inputs are the sensed values of sensors.xml. Output conventions follow the pilot inceptors
  (docs/interfaces.md): column +1 aft, aileron +1 right roll, rudder +1 nose right (as the pedal).
  Gains and the tuning measurements are documented in docs/fbw-law.md.
-->
<system name="autopilot">

 <property value="0.06">fcs/ap/param/theta-kp-1_deg</property>
 <property value="0.01">fcs/ap/param/theta-ki-1_deg_s</property>
 <property value="0.06">fcs/ap/param/theta-kd-s_deg</property>
 <property value="0.05">fcs/ap/param/speed-kp-1_mps</property>
 <property value="0.01">fcs/ap/param/speed-ki-1_mps_s</property>
 <property value="0.08">fcs/ap/param/phi-kp-1_deg</property>
 <property value="0.001">fcs/ap/param/phi-ki-1_deg_s</property>
 <property value="0.1">fcs/ap/param/roll-rate-kd-s_deg</property>
 <property value="0.2">fcs/ap/param/yaw-damper-k-s_deg</property>
 <property value="0.1">fcs/ap/param/sideslip-k-1_deg</property>

 <property value="0">fcs/ap/channels-running</property>
 <property value="0">fcs/ap/engaged-previous</property>

 <channel name="autopilot engagement">
  <fcs_function name="fcs/ap/channels-running">
   <description>1 while engaged and in the first frame after disengagement (the tracking
    channels then reset their integrators and zero their outputs), else 0</description>
   <function>
    <ifthen>
     <or>
      <ge><property>fcs/ap/engaged</property><value>0.5</value></ge>
      <ge><property>fcs/ap/engaged-previous</property><value>0.5</value></ge>
     </or>
     <value>1</value>
     <value>0</value>
    </ifthen>
   </function>
  </fcs_function>
  <pure_gain name="fcs/ap/engaged-previous">
   <description>the engage flag of this frame, read as the previous frame's by the next one</description>
   <input>fcs/ap/engaged</input>
   <gain>1</gain>
  </pure_gain>
  <fcs_function name="fcs/ap/integrator-trigger">
   <description>-1 resets the autopilot integrators while it is disengaged, 0 integrates</description>
   <function>
    <ifthen>
     <lt><property>fcs/ap/engaged</property><value>0.5</value></lt>
     <value>-1</value>
     <value>0</value>
    </ifthen>
   </function>
  </fcs_function>
  <switch name="fcs/ap/throttle-hold-norm">
   <description>throttle lever at engagement: follows lever 0 while disengaged, then holds</description>
   <default value="fcs/ap/throttle-hold-norm"/>
   <test value="fcs/throttle-cmd-norm[0]">
    fcs/ap/engaged LT 0.5
   </test>
  </switch>
  <washout_filter name="fcs/ap/yaw-rate-washout-deg_sec">
   <description>body yaw rate through a 3 s washout (deg/s): damps the Dutch roll without
    opposing the steady turn rate</description>
   <input>sensors/r-deg_sec</input>
   <c1>0.3333333333333333</c1>
  </washout_filter>
 </channel>

 <channel name="autothrottle" execute="fcs/ap/channels-running">
  <summer name="fcs/ap/airspeed-error-mps">
   <input>fcs/ap/airspeed-cmd-mps</input>
   <input>-sensors/airspeed-mps</input>
  </summer>
  <pid name="fcs/ap/throttle-pi-norm">
   <description>PI on the true-airspeed error (throttle fraction)</description>
   <input>fcs/ap/airspeed-error-mps</input>
   <kp>fcs/ap/param/speed-kp-1_mps</kp>
   <ki type="rect">fcs/ap/param/speed-ki-1_mps_s</ki>
   <kd>0</kd>
   <trigger>fcs/ap/integrator-trigger</trigger>
  </pid>
 </channel>

 <channel name="pitch attitude hold" execute="fcs/ap/channels-running">
  <summer name="fcs/ap/theta-error-deg">
   <input>fcs/ap/theta-cmd-deg</input>
   <input>-sensors/theta-deg</input>
  </summer>
  <pid name="fcs/ap/theta-pi-norm">
   <description>PI on the pitch-attitude error (column fraction)</description>
   <input>fcs/ap/theta-error-deg</input>
   <kp>fcs/ap/param/theta-kp-1_deg</kp>
   <ki type="rect">fcs/ap/param/theta-ki-1_deg_s</ki>
   <kd>0</kd>
   <trigger>fcs/ap/integrator-trigger</trigger>
  </pid>
  <fcs_function name="fcs/ap/column-cmd-norm">
   <description>column demand: PI on theta error with pitch-rate damping (D term on the measured
    rate, so a step in the command does not kick the column); 0 while disengaged</description>
   <function>
    <ifthen>
     <lt><property>fcs/ap/engaged</property><value>0.5</value></lt>
     <value>0</value>
     <difference>
      <property>fcs/ap/theta-pi-norm</property>
      <product><property>fcs/ap/param/theta-kd-s_deg</property><property>sensors/q-deg_sec</property></product>
     </difference>
    </ifthen>
   </function>
   <clipto><min>-1</min><max>1</max></clipto>
  </fcs_function>
 </channel>

 <channel name="bank angle hold" execute="fcs/ap/channels-running">
  <summer name="fcs/ap/phi-error-deg">
   <input>fcs/ap/phi-cmd-deg</input>
   <input>-sensors/phi-deg</input>
  </summer>
  <pid name="fcs/ap/phi-pi-norm">
   <input>fcs/ap/phi-error-deg</input>
   <kp>fcs/ap/param/phi-kp-1_deg</kp>
   <ki type="rect">fcs/ap/param/phi-ki-1_deg_s</ki>
   <kd>0</kd>
   <trigger>fcs/ap/integrator-trigger</trigger>
  </pid>
  <fcs_function name="fcs/ap/aileron-cmd-norm">
   <description>wheel demand: PI on bank error with roll-rate damping; 0 while disengaged</description>
   <function>
    <ifthen>
     <lt><property>fcs/ap/engaged</property><value>0.5</value></lt>
     <value>0</value>
     <difference>
      <property>fcs/ap/phi-pi-norm</property>
      <product><property>fcs/ap/param/roll-rate-kd-s_deg</property><property>sensors/p-deg_sec</property></product>
     </difference>
    </ifthen>
   </function>
   <clipto><min>-1</min><max>1</max></clipto>
  </fcs_function>
 </channel>

 <channel name="yaw damper and turn coordination" execute="fcs/ap/channels-running">
  <fcs_function name="fcs/ap/rudder-cmd-norm">
   <description>pedal demand (+1 nose right): yaw damper on the washed-out yaw rate and sideslip
    feedback for turn coordination; 0 while disengaged</description>
   <function>
    <ifthen>
     <lt><property>fcs/ap/engaged</property><value>0.5</value></lt>
     <value>0</value>
     <difference>
      <product><property>fcs/ap/param/sideslip-k-1_deg</property><property>sensors/beta-deg</property></product>
      <product><property>fcs/ap/param/yaw-damper-k-s_deg</property><property>fcs/ap/yaw-rate-washout-deg_sec</property></product>
     </difference>
    </ifthen>
   </function>
   <clipto><min>-1</min><max>1</max></clipto>
  </fcs_function>
 </channel>
 <channel name="autopilot throttle output">
  <fcs_function name="fcs/ap/throttle-cmd-norm">
   <function>
    <sum>
     <property>fcs/ap/throttle-hold-norm</property>
     <ifthen>
      <lt><property>fcs/ap/engaged</property><value>0.5</value></lt>
      <value>0</value>
      <property>fcs/ap/throttle-pi-norm</property>
     </ifthen>
    </sum>
   </function>
   <clipto><min>0</min><max>1</max></clipto>
  </fcs_function>
 </channel>
</system>
