"""Size limits on what a model file may hold, checked before any expensive work.

Each bounds the cost of one stage: far beyond anything a real model needs, small enough
that a hostile or corrupted file fails in milliseconds with a located error instead of
exhausting the stack, the memory or the patience of whoever runs dynco. The numbers are
documented in docs/model-format.md (Errors).
"""
from __future__ import annotations

MAX_FILE_BYTES = 1_000_000
MAX_NESTING = 32
"""Nested YAML lists and mappings; PyYAML's composer recurses once per level."""
MAX_SCALAR_CHARS = 100_000
MAX_NUMBER_CHARS = 400
"""Characters of a YAML number or an expression's literal: a double needs 309 digits at most,
and Python refuses to convert integers of more than 4300."""
MAX_EXPANDED_SIZE = 2_000_000
"""Characters of all values with YAML aliases expanded: a few anchors may otherwise stand for
gigabytes (an alias-amplified state-space block)."""
MAX_NAME_CHARS = 64
MAX_UNIT_CHARS = 100
MAX_UNIT_NESTING = 8
MAX_UNIT_EXPONENT = 12
MAX_BLOCK_ORDER = 32
MAX_NOISE_COMPONENTS = 4096
"""Cosines of one noise signal: each is a term of every right-hand-side evaluation."""
"""States of one linear block: its realisation is built and checked symbolically."""
