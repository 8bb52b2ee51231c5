"""Lookup tables (`tables:`): 1-D and 2-D data, inline or from CSV, read, validated and
replaced in expressions by their interpolation (docs/model-format.md, "Lookup tables")."""
