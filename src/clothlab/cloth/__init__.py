"""Cloth objects, materials, meshes, start configurations and state measurements."""
