"""The synthetic depth-sequence dataset: cheap geometric deformation of procedural garments, numpy
rendering, sensor noise, sharded npz files with a manifest (see docs/perception.md)."""
