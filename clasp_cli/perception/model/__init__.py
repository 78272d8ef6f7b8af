"""The detector's networks: a ViT encoder over spacetime patches, the MAE reconstruction decoder for
pre-training, and the ViTPose-like heatmap head for keypoints. Importing this package imports torch."""

from clasp_cli.perception.model.config import ModelConfig
from clasp_cli.perception.model.heads import KeypointModel
from clasp_cli.perception.model.mae import MaskedAutoencoder, random_masking
from clasp_cli.perception.model.vit import ViTEncoder

__all__ = ["KeypointModel", "MaskedAutoencoder", "ModelConfig", "ViTEncoder", "random_masking"]
