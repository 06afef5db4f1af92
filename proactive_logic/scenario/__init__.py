"""Scenario directories: PDDL plus a scenario file, compiled to a system."""
