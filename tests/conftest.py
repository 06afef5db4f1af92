import os
import signal
import sys
import tempfile
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

sys.path.insert(0, str(Path(__file__).parent))

settings.register_profile("ci", max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", max_examples=60, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

# the parsed-PDDL cache (proactive_logic/scenario/pddl_data.py) of this run, apart from the user's
os.environ.setdefault("PROACTIVE_CACHE_DIR", tempfile.mkdtemp(prefix="proactive-test-cache-"))

ROOT = Path(__file__).resolve().parent.parent
HIKING = ROOT / "examples" / "hiking"


@pytest.fixture(scope="session")
def hiking():
    from proactive_logic.scenario.loading import load

    return load(HIKING)


@pytest.fixture(scope="session")
def hiking_pipeline(hiking):
    from proactive_logic.pipeline.decision import Pipeline

    return Pipeline(hiking.scenario, hiking.system)


SLOW_FIRST = ("test_proofs.py::test_each_theorem_at_the_full_bound", "test_concurrency.py", "test_engines.py::test_",
              "test_check.py::test_both_checkers", "test_engine.py::test_engine_equals", "test_planning.py::test_in_process")


def pytest_collection_modifyitems(items):
    """The long tests first, so that the two workers (pytest-xdist) end together."""
    items.sort(key=lambda item: not any(mark in item.nodeid for mark in SLOW_FIRST))


@pytest.fixture(autouse=True)
def _temporary_files_of_the_test(tmp_path_factory, monkeypatch):
    """What a command makes in the temporary directory (``prove``'s directory of
    its own, say) goes to a directory of the test's, removed with pytest's."""
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path_factory.mktemp("tmp")))


SIGNAL_LIMIT = 30.0
"""Seconds a test allows from a signal to the end of what it interrupts.  It is about
correctness, not speed: every test gives the command far more work than this (minutes on an
idle machine, more under load), so a signal that is acted on ends it well within the limit
and one that is not ends it only with the work.  How fast a signal is acted on, idle and
under load, is measured by benchmarks/signals.py (docs/performance.md has the figures)."""


def handlers_installed(pid: int, timeout: float = 300.0) -> None:
    """Wait until the command's process ``pid`` has installed its own SIGTERM handler (its
    ``main()`` has begun): the moment after which every signal is the command's to act on.
    Before it, the interpreter is still starting (site, the entry point's first import), and a
    Ctrl-C is Python's own ("Fatal Python error: init_import_site", a traceback)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            status = Path(f"/proc/{pid}/status").read_text()
        except OSError:
            return                          # it has ended: the caller sees how
        caught = next((int(line.split()[1], 16) for line in status.splitlines() if line.startswith("SigCgt:")), 0)
        if caught & (1 << (signal.SIGTERM - 1)):
            return
        time.sleep(0.002)
    raise AssertionError(f"process {pid} installed no SIGTERM handler within {timeout} s")


def processes_marked(mark: str) -> list[int]:
    """The processes whose environment carries ``mark`` (the command's and all it started)."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                if mark.encode() in (entry / "environ").read_bytes():
                    found.append(int(entry.name))
            except OSError:
                pass
    return found
