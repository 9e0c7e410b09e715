<?xml version="1.0"?>
<!--
  Thruster of the transport747 turbofans: JSBSim's "direct" thruster passes the engine's thrust
  through unchanged along the thruster axis (set in transport747.xml: 2.5 deg nose-up to the FRL).
-->
<direct name="direct">
</direct>
