"""Flight safety windows: safety palette, safety spectra, the risk value R over command grids."""
