"""Sweeps on Dask (``proactive sweep``, ``prove --sweep``; docs/sweep.md): the
cluster, embedded or remote (:mod:`.cluster`, its host process :mod:`.cluster_host`),
a grid of a scenario's parameter values and each cell's answer (:mod:`.cells`),
and the theorem catalogue, a task per theorem (:mod:`.proofs`)."""
