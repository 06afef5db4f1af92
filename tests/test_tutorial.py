"""docs/tutorial.md, followed mechanically: its files are examples/medication's, its commands run."""

from __future__ import annotations

import re
import shlex

from conftest import ROOT
from proactive_logic.cli import main

BLOCK = re.compile(r"<!-- (file|append|run)(?:: ([^>]*?))? -->\n```\w*\n(.*?)```", re.S)


def test_following_the_tutorial_builds_the_medication_example(tmp_path, monkeypatch, capsys):
    text = (ROOT / "docs" / "tutorial.md").read_text()
    monkeypatch.chdir(tmp_path)
    commands = 0
    for kind, arg, body in BLOCK.findall(text):
        if kind == "file":
            (tmp_path / arg).write_text(body)
        elif kind == "append":
            with open(tmp_path / arg, "a") as f:
                f.write(body)
        else:
            expected = int(arg.split()[-1]) if arg else 0
            for line in body.strip().splitlines():
                argv = shlex.split(line)
                assert argv[0] == "proactive"
                assert main(argv[1:]) == expected, line
                commands += 1
    capsys.readouterr()
    for name in ("domain.pddl", "problem.pddl", "scenario.toml", "properties.toml"):
        assert (tmp_path / name).read_text() == (ROOT / "examples" / "medication" / name).read_text(), name
    assert commands >= 10
    assert (tmp_path / "day.svg").stat().st_size > 10_000 and (tmp_path / "late.png").read_bytes()[:4] == b"\x89PNG"
