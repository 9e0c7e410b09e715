"""icerisk statistics: extreme-value marginals, copulas, risk probabilities (no simulation imports)."""
