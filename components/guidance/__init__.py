"""Guidance: the sources of what the controllers follow (planned reference, ground path)."""
