"""Geometry: polygons, C-free slices and their convex regions."""
