"""The velocity-control loop of the paper: its simulation and actuator trajectories."""
