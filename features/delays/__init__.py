"""Transport delays `delay(e, T[, T_max])`: their check (validate.py), their lowering to
history buffers (flatten.py) and the delay lines the targets keep (ir.py)."""
