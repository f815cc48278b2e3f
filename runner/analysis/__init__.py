"""Offline analysis tools built on the System builder (controller verification)."""
