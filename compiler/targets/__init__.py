"""What each target adds after the derived code blocks: simulation.py (the CVODE model
file), embedded/ (the fixed-step loop, its step-stability check and cost report)."""
