"""The simulated world: scene assembly, the Newton model, stepping, sensors, recording."""
