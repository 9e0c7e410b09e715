"""icerisk harness: everything that flies (JSBSim session, native model, pilot, campaigns)."""

__version__ = "0.1.0"
