"""The Python DSL: builder.py builds the same ModelIR as a model file, from Python code."""
