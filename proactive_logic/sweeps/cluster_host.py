"""The embedded Dask cluster in a process of its own: a script run by
:mod:`proactive_logic.sweeps.cluster` (it imports nothing of the package;
the workers it starts do, to run the cells).

    python cluster_host.py WORKERS LOCAL_DIRECTORY

It starts a ``LocalCluster`` of WORKERS processes of one thread each, no
dashboard, the scheduler on a free port of 127.0.0.1, the working files in
LOCAL_DIRECTORY; prints ``{"address": "tcp://127.0.0.1:PORT"}`` on one line
(or ``{"error": <one line>}``); and closes the cluster when its standard
input ends (the command is done, or gone).  The command runs it in a session
of its own, so that a terminal's Ctrl-C reaches the command alone, which
decides; at a signal the command kills the whole session at once.
"""

from __future__ import annotations

import json
import os
import sys

if sys.path and os.path.abspath(sys.path[0] or ".") == os.path.dirname(os.path.abspath(__file__)):
    del sys.path[0]     # this directory's modules are the package's, not top-level ones


def main() -> int:
    workers, directory = int(sys.argv[1]), sys.argv[2]
    try:
        import distributed

        cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                           dashboard_address=None, local_directory=directory, scheduler_port=0,
                                           host="127.0.0.1", scheduler_kwargs={"dashboard_address": "127.0.0.1:0"})
    except Exception as error:
        print(json.dumps({"error": " ".join(f"{type(error).__name__}: {error}".split())}), flush=True)
        return 1
    print(json.dumps({"address": cluster.scheduler_address}), flush=True)
    try:
        sys.stdin.read()  # until the command closes it, or ends
    finally:
        cluster.close(timeout=10)
    return 0


if __name__ == "__main__":
    sys.exit(main())
