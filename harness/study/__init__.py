"""The study end to end and its displays: factor table, JSBSim-vs-native comparison, report, HUD."""
