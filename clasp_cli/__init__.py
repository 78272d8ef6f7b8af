"""CLASP: general-purpose clothes manipulation with semantic keypoints."""

__version__ = "0.1.0"
