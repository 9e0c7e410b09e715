"""The JSBSim backend, the reference: session, trim and modes, flying a scenario.

The only package that imports ``jsbsim``.
"""
