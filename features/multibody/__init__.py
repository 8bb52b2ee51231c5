"""The `multibody:` section (docs/multibody.md): ir.py (MultibodyIR), reader.py (YAML),
builder.py (Python DSL), validate.py (scopes), flatten.py (prefixed names, one merged
system) and phase.py (FlatModel -> equations of motion by Jourdain's principle)."""
