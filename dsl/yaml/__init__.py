"""The YAML front end: model.py reads a file and its components into ModelIR, one reader
per section (analysis.py, blocks.py, embedded.py), all on the node reader of nodes.py."""
