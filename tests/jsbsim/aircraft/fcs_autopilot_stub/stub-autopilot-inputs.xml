<?xml version="1.0"?>
<!-- Inputs of the system under test, written by the test (on the aircraft they are
     written by other systems or declared in interface.xml). -->
<system name="stub-autopilot-inputs">
 <property value="0">fcs/ap/engaged</property>
 <property value="0">fcs/ap/airspeed-cmd-mps</property>
 <property value="0">fcs/ap/theta-cmd-deg</property>
 <property value="0">fcs/ap/phi-cmd-deg</property>
 <property value="0">sensors/airspeed-mps</property>
 <property value="0">sensors/theta-deg</property>
 <property value="0">sensors/q-deg_sec</property>
 <property value="0">sensors/phi-deg</property>
 <property value="0">sensors/p-deg_sec</property>
 <property value="0">sensors/r-deg_sec</property>
 <property value="0">sensors/beta-deg</property>
 <property value="0">fcs/throttle-cmd-norm[0]</property>
 <!-- written by the session after every reset to start the engines; the stub has none -->
 <property value="0">propulsion/set-running</property>
</system>
