"""The phases: pure functions, one entry each, from one IR to the next (compiler/ir/).
Only compiler/pipeline.py chains them."""
