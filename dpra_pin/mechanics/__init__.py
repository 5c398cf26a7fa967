"""Mechanics of the closed-loop DPRA: statics, dynamics, their integration, motor torques."""
