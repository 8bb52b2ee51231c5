"""The model as read, dataclasses only: model.py (ModelIR and its declarations) and one
module per section (analysis.py, blocks.py, embedded.py); multibody's is in features/."""
