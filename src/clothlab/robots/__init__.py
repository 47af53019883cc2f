"""Panda and TIAGo robots: specs, IK, dynamics, trajectories, grippers, controllers."""
