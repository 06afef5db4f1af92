"""The closed loop of a proactive policy and the checks of its properties (see closed_loop.py)."""
