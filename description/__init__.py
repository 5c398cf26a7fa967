"""The DPRA description (xacro, parameters, loop closures), packaged as data.

Installed as ``dpra_pin.data``; found with ``importlib.resources``.
"""
