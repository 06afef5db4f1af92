"""Types are checked (issue 30): .ci/typecheck.py, as CI runs it."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _typecheck():
    spec = importlib.util.spec_from_file_location("typecheck", ROOT / ".ci" / "typecheck.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_no_type_error_where_none_may_be_and_never_more_than_the_baseline():
    pytest.importorskip("mypy")
    check = _typecheck()
    assert check.problems(check.errors()) == []


def test_the_check_fails_on_an_error_in_a_clean_package_and_above_the_baseline():
    check = _typecheck()
    clean = [f"{ROOT}/proactive_logic/model/system.py:1: error: x  [misc]"]
    assert check.problems(clean)[0].startswith("1 type errors where there must be none")
    many = [f"{ROOT}/proactive_logic/cli/check.py:{i}: error: x  [misc]" for i in range(10_000)]
    assert "more than the baseline" in check.problems(many)[-1]


def test_the_package_says_it_is_typed():
    assert (ROOT / "proactive_logic" / "py.typed").is_file()
