"""The theorem catalogue, importable as ``proactive_logic.proofs``."""
