<?xml version="1.0"?>
<!--
  Initial conditions of the study point of the seed paper: 3000 m, 120 m/s true airspeed, level,
  wings level, heading north, on the equator (as harness.fdm sets them), engines running.
  Trim after loading it (the weight, CG and flaps are set through harness.aircraft).
-->
<initialize name="reset-study">
  <latitude unit="DEG"> 0.0 </latitude>
  <longitude unit="DEG"> 0.0 </longitude>
  <altitude unit="M"> 3000.0 </altitude>
  <vt unit="FT/SEC"> 393.700787 </vt>  <!-- 120 m/s -->
  <gamma unit="DEG"> 0.0 </gamma>
  <psi unit="DEG"> 0.0 </psi>
  <phi unit="DEG"> 0.0 </phi>
  <beta unit="DEG"> 0.0 </beta>
  <running> -1 </running>
</initialize>
