"""The Python API (docs/api.md): its recipes run as doctests, and the top level names every job."""

from __future__ import annotations

import doctest
from pathlib import Path

import proactive_logic as pl

ROOT = Path(__file__).resolve().parent.parent


def test_the_api_recipes_run():
    failed, tried = doctest.testfile(str(ROOT / "docs" / "api.md"), module_relative=False,
                                     optionflags=doctest.NORMALIZE_WHITESPACE)
    assert tried >= 15 and failed == 0


def test_every_job_is_on_the_top_level():
    for name in ("load", "decide", "evaluate", "check", "crosscheck", "recognize", "prove", "explain",
                 "sensitivity", "sweep", "synthesize", "draw", "decision_table", "verdict_text", "interval_text", "pipeline_of", "Pipeline", "Mode", "Verdict", "Decision"):
        assert callable(getattr(pl, name)), name
    assert set(pl.__all__) >= {"decide", "check", "sweep"}


def test_no_subpackage_shadows_a_top_level_name():
    """A function named as a subpackage would be replaced by it once the subpackage is imported."""
    import importlib
    import pkgutil

    for module in pkgutil.walk_packages(pl.__path__, "proactive_logic."):
        if module.name.endswith(("__main__", "cluster_host", "cvc5_worker")):
            continue
        importlib.import_module(module.name)
    for name in pl.__all__:
        value = getattr(pl, name)
        assert not isinstance(value, type(pl)), f"proactive_logic.{name} is a module"


def test_a_pipeline_serves_every_call_on_one_loaded_system():
    hiking = pl.load("hiking")
    assert pl.pipeline_of(hiking) is pl.pipeline_of(hiking)
    assert pl.pipeline_of(hiking) is not pl.pipeline_of(pl.load("hiking"))


def test_the_api_refuses_as_the_command_does():
    import pytest

    with pytest.raises(pl.InputError, match="s9"):
        pl.decide("hiking", "s9")
    with pytest.raises(pl.InputError, match="explicit system has eqm only"):
        pl.decide(_explicit(), "breakfast", "hirr")


def _explicit() -> str:
    import tempfile

    from proactive_logic.cli import main

    out = Path(tempfile.mkdtemp(prefix="proactive-api-")) / "medication.json"
    assert main(["export", "medication", "-o", str(out)]) == 0
    return str(out)
