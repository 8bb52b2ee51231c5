"""The compiler's intermediate representations, dataclasses only, in pipeline order:
flat.py (FlatModel) -> system.py (OdeSystem) -> code.py (DerivedModel)."""
