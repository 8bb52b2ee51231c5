"""The embedded target: codegen.py (DerivedModel -> C loop), build.py (end to end: options,
pipeline, stability check, host harness, cost report), cli.py (the `dynco build` options)."""
