"""The embedded planner's wing: the planner itself (planner.py), the retrieval of a seen example, the
garment layouts plan geometry is computed on, paper-folding geometry, flattening cycles, and the naming of
points in the plan language. Offline and deterministic."""
