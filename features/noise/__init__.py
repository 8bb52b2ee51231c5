"""Band-limited random inputs (`noise:`): reader, validator and their lowering to a sum of
seeded cosines (docs/model-format.md, "Noise inputs")."""
