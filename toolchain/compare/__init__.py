"""Judging a backend's pixels against the float64 reference (and each other)."""
