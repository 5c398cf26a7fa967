"""The robot model: the xacro description, Pinocchio's closed-loop model, collisions and home."""
