"""icerisk statistics: extreme-value marginals, copulas, risk probabilities.

This package never imports the simulation (``harness``).
"""
