"""The plan and task languages: pydantic models, parsers, the semantic checker and diagnostics.

Imports neither torch nor pybullet: `clasp validate` must start fast.
"""
