"""Pictures of a scenario: the paper's Figure 3 and runs or traces drawn over it."""
