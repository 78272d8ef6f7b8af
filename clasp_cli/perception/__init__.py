"""Semantic keypoint perception: synthetic depth dataset, MAE pre-training, heatmap detection, metrics.

Importing this package is light (no torch, no cv2): the heavy modules are imported where they are used,
so `clasp --help` and the planning code stay fast.
"""
