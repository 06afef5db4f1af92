"""Synthesis (``proactive synthesize``): the values of Des rules for which a property
holds on the closed loop, as exact boxes -- the search (:mod:`.synthesizer`), the
linear terms the degrees are in the parameters (:mod:`.linear`) and the regions z3
proves (:mod:`.region`)."""
