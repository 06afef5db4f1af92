"""What several commands share: opening the engine and the pipeline the
arguments name, the start state, and writing the output."""

from __future__ import annotations

import argparse
import json
import os
import shlex
import sys
from pathlib import Path
from typing import Callable, Sequence

from ..engines.protocol import make_engine
from ..errors import ExitCode, InputError, one_line
from ..io.files import write_atomically
from ..io.resources import DEFAULT_SCENARIO, resolve
from ..model.conventions import NAMED as CONVENTIONS
from ..model.conventions import Conventions
from ..pipeline.decision import Pipeline
from ..scenario.loading import Loaded
from ..scenario.system import ScenarioSystem
from ..scenario.values import LOOKAHEAD, setting, with_values
from ..vocabulary import AspEncoding, engine_name


def with_settings(loaded: Loaded, args: argparse.Namespace) -> Loaded:
    """``loaded`` with ``--set NAME=VALUE`` applied (:mod:`proactive_logic.scenario.values`)."""
    texts = getattr(args, "set", None) or []
    if not texts:
        return loaded
    if loaded.scenario is None:
        raise InputError(loaded.source, "--set", "changes a scenario's Des rules, e or K: give a scenario directory")
    values: dict = {}
    for text in texts:
        p, v = setting(loaded.scenario, text)
        if p in values:
            raise InputError(loaded.source, "--set", f"{p.name} is set twice")
        values[p] = v
    scenario = with_values(loaded.scenario, {p.name: v for p, v in values.items()})
    if getattr(args, "lookahead", None) is not None and any(p.name == LOOKAHEAD for p in values):
        raise InputError(loaded.source, "--set", "K is set twice (--set K=... and -K)")
    return Loaded(loaded.source, ScenarioSystem(scenario), scenario.lookahead, scenario)


def conventions_of(args: argparse.Namespace) -> Conventions:
    return CONVENTIONS[getattr(args, "conventions", "default")]


def lookahead_of(loaded: Loaded, args: argparse.Namespace) -> int:
    """``-K`` if given, else the system's own look-ahead."""
    return loaded.lookahead if args.lookahead is None else args.lookahead


def engine_of(loaded: Loaded, args: argparse.Namespace):
    name = engine_name(args.engine, getattr(args, "asp_encoding", AspEncoding.EXPLICIT))
    return make_engine(name, loaded.system, conventions_of(args), timeout=getattr(args, "solver_timeout", None))


def pipeline_of(loaded: Loaded, args: argparse.Namespace, engine=None) -> Pipeline:
    assert loaded.scenario is not None and isinstance(loaded.system, ScenarioSystem)
    return Pipeline(loaded.scenario, loaded.system, engine or engine_of(loaded, args), args.planner, args.planner_timeout)


def start_of(loaded: Loaded, args: argparse.Namespace) -> str:
    """The start state's name: --state, else the scenario's initial state."""
    name = args.state or loaded.initial
    if name is None:
        raise InputError(loaded.source, "--state", "give the start state with --state (this system has no initial state)")
    loaded.state(name)
    return name


def shown(given: str | None, path: str | Path, scenario=None, settings: Sequence[str] = ()) -> str:
    """How an answer names its input: a built-in example by the name it was given
    by (``hiking (built-in)``), a scenario by its ``name`` and the file read
    (``cooking (scenario.toml)``), else the path read; then every ``--set`` in force."""
    if given is not None and resolve(given) != Path(given):
        text = f"{given} (built-in)"
    elif scenario is not None and scenario.name and scenario.name != str(path):
        text = f"{scenario.name} ({path})"
    else:
        text = str(path)
    return text + settings_text(settings)


def settings_text(settings: Sequence[str]) -> str:
    """``, --set NAME=VALUE`` for each setting in force (empty without)."""
    return "".join(f", --set {s}" for s in settings)


def source_of(args: argparse.Namespace, loaded: Loaded, given: str | None) -> str:
    """:func:`shown` for a command's input ``given`` (``None``: the built-in default)."""
    return shown(given if given is not None else DEFAULT_SCENARIO, loaded.source, loaded.scenario,
                 getattr(args, "set", None) or ())


def hint_path(output: str) -> str:
    """An output file as a generated file's run hint names it: its absolute path,
    shell-quoted, so the hint runs from any directory (``-``: standard input)."""
    return "-" if output == "-" else shlex.quote(os.path.abspath(output))


def write_output(output: str, text: str) -> None:
    """An output file, or standard output for ``-``."""
    if output == "-":
        sys.stdout.write(text)
    else:
        write_atomically(output, text)
        print(one_line(f"wrote {output}"), file=sys.stderr)


def incomplete(reason: str) -> int:
    """The one rule for an answer cut short (exit 4): what was found is already printed and
    written, marked incomplete (``"complete": false``); standard error gets this one line."""
    print(one_line(f"proactive: incomplete: {reason}"), file=sys.stderr)
    return ExitCode.TIMEOUT


def print_json(data: object) -> None:
    print(json.dumps(data, indent=2))


def answer(args: argparse.Namespace, document: dict, text: Callable[[], list[str]], ok: bool) -> int:
    """A check's answer: the JSON ``document`` with ``--json``, else the lines of
    ``text()``; exit 0 when ``ok``, else 1."""
    if args.json:
        print_json(document)
    else:
        for line in text():
            print(line)
    return ExitCode.OK if ok else ExitCode.NEGATIVE


def note_free_run_only_goals(loaded: Loaded) -> None:
    """One line on standard error for each goal HIRR cannot plan for because only the
    free-run makes one of its atoms (:mod:`~proactive_logic.scenario.goal_reach`)."""
    from ..scenario.goal_reach import free_run_only

    if loaded.scenario is not None:
        for found in free_run_only(loaded.scenario):
            print(one_line(f"note: {found.text()}"), file=sys.stderr)
