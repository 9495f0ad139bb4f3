"""The robot's low-level control layer: controllers that turn sensor readings into joint commands."""
