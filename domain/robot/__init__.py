"""The robot's description: joint names and order, frames, and its Pinocchio/coal model."""
