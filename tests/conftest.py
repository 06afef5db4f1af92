import os
import signal
import sys
import tempfile
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

sys.path.insert(0, str(Path(__file__).parent))

from budget import PROFILE  # noqa: E402
"""Which tests run: ``default`` (what CI runs: every test but the long ones, hypothesis
at 50 examples a property) or ``long`` (everything, 300 examples a property); see the
README's Tests section."""
if PROFILE not in ("default", "long"):
    raise pytest.UsageError(f"PROACTIVE_TEST_PROFILE={PROFILE!r}: expected default or long")
settings.register_profile("ci", max_examples=300 if PROFILE == "long" else 50, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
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
              "test_check.py::test_both_checkers", "test_engine.py::test_engine_equals", "test_planning.py::test_in_process",
              # the default profile's longest (--durations): started first, so that the two workers end together
              "test_notebook.py", "test_newcomer.py::test_the_readme_examples", "test_sweep.py::test_two_workers",
              "test_sweep.py::test_prove_sweep", "test_hostile.py::test_a_signal_ends", "test_unbounded.py::test_every",
              "test_recheck.py::test_the_stored", "test_recheck.py::test_an_edited", "test_api.py::test_the_api_recipes")


LONG = (
    "tests/test_unbounded.py::test_the_unbounded_definitions_give_the_reference_values_on_a_concrete_system",
    "tests/test_unbounded.py::test_a_false_statement_is_not_proved",
    "tests/test_unbounded.py::test_the_stored_queries_are_the_ones_prove_writes",
    "tests/test_check.py::test_an_explicit_system_needs_its_properties_file_named",
    "tests/test_cli.py::test_export_then_opps_on_the_file",
    "tests/test_planning.py::test_in_process_equals_fast_downward_on_the_scenarios",
    "tests/test_concurrency.py::test_concurrent_runs_in_one_directory_agree_with_a_run_alone[fast-downward-opt",
    "tests/test_export.py::test_the_whole_hiking_system_answers_as_the_scenario",
    "tests/test_export.py::test_opps_json_on_the_export_is_the_scenarios",
    "tests/test_proofs.py::test_each_theorem_at_the_full_bound",
    "tests/test_synthesis.py::test_early_policy_with_a_formula_on_des",
    "tests/test_synthesis.py::test_a_slanted_region_is_given_as_cells_that_match_check_everywhere",
    "tests/test_types.py::test_no_type_error_where_none_may_be_and_never_more_than_the_baseline",  # .ci/run runs it
    "tests/test_contracts.py::test_a_real_memory_limit_is_one_line_and_exit_6",
    "tests/test_cyclic.py::test_the_daily_properties_are_as_expected_with_every_checker[asp]",
    "tests/test_export.py::test_a_slice_at_given_states_keeps_their_names",
    "tests/test_synthesis.py::test_a_region_of_boxes_in_two_values_matches_check",
    # SIGTERM as SIGINT: the same handler, the other exit code (130 runs by default)
    "tests/test_hostile.py::test_a_signal_ends_a_command_with_its_exit_code_and_no_traceback[15-143]",
    "tests/test_sweep.py::test_a_signal_stops_the_cluster_at_once[15-143-terminated]",
    "tests/test_signals.py::test_prove_ends_promptly_inside_the_solvers[15-143]",
    "tests/test_signals.py::test_recognize_ends_promptly_and_kills_the_planner[15-143]",
    # no line wider than the terminal: 80 and 100 columns by default, 120 as well in the long profile
    "tests/test_newcomer.py::test_no_line_is_wider_than_the_terminal[120-",
    # the whole of hiking's 59,905 states written (5 s): a slice or a small system by default
    "tests/test_contracts.py::test_a_closed_pipe_is_one_line_and_exit_2",
    "tests/test_cli.py::test_every_help_example_runs[proactive export hiking -o hiking.json]",
    # a cluster of two workers: test_sweep.py::test_two_workers_give_the_table_of_one_and_of_run by default
    "tests/test_cli.py::test_every_help_example_runs[proactive sweep hiking --grid dirty_dishes=0..1/2:2 --grid K=1..2 --workers 2]",
    # each policy and each example is in another case of the default profile
    "tests/test_synthesis.py::test_the_region_matches_check_on_every_example[errand-F intends(shopping)",
    "tests/test_cyclic_differential.py::test_explicit_asp_and_storm_agree[none-bounded]",
    # each cost model and each of the two readers in another case of the default profile
    "tests/test_planning.py::test_in_process_costs_equal_fast_downward_on_random_domains[mixed-False]",
    "tests/test_planning.py::test_in_process_costs_equal_fast_downward_on_random_domains[unit-True]",
    "tests/test_planning.py::test_in_process_costs_equal_fast_downward_on_random_domains[none-True]",
)
"""The long profile's own tests (node id prefixes), measured with ``--durations``: each
takes long and covers what a faster test covers on smaller inputs; they run with
``PROACTIVE_TEST_PROFILE=long``, and so does ``@pytest.mark.long``."""


def pytest_configure(config):
    config.addinivalue_line("markers", "long: run only in the long profile (PROACTIVE_TEST_PROFILE=long)")


def pytest_collection_modifyitems(config, items):
    """The long tests first, so that the two workers (pytest-xdist) end together; in
    the default profile the long profile's own tests are left out (deselected)."""
    if PROFILE != "long":
        kept, left = [], []
        for item in items:
            long = item.get_closest_marker("long") is not None or item.nodeid.startswith(LONG)
            (left if long else kept).append(item)
        if left:
            config.hook.pytest_deselected(items=left)
            items[:] = kept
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
