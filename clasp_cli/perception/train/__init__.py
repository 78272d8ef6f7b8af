"""Training of both stages: MAE pre-training and keypoint fine-tuning, resumable and deterministic."""
