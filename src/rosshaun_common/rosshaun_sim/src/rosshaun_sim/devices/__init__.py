"""Serial devices of the simulated robot on pseudo-terminals (see base.py)."""
