"""The DPRA description (xacro, parameters, loop closures), packaged as data.

Installed as ``dpra_pin.description``; found with ``importlib.resources``.
"""
