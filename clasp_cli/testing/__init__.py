"""Helpers for testing clasp and tools built on it (the fuzz harness); not used by the commands."""
