"""Pictures: the hiking graph as SVG, PNG and DOT, with a run or a trace drawn over it."""

from __future__ import annotations

import json
import struct
import xml.etree.ElementTree as ET

import pytest

from conftest import HIKING
from proactive_logic.cli import main
from proactive_logic.picture.scene import des_colour
from fractions import Fraction

SVG_NS = "{http://www.w3.org/2000/svg}"


def svg_texts(path) -> str:
    root = ET.parse(path).getroot()
    assert root.tag == f"{SVG_NS}svg"
    return " ".join(t.text or "" for t in root.iter(f"{SVG_NS}text"))


def test_the_hiking_graph_as_svg_shows_every_state_of_the_run(tmp_path, hiking):
    out = tmp_path / "table4.svg"
    assert main(["graph", str(HIKING), "--run", "table4", "-o", str(out)]) == 0
    assert 20_000 < out.stat().st_size < 2_000_000
    text = svg_texts(out)
    for name in [*hiking.scenario.run("table4").states, "s1.1", "s4.3"]:
        assert name in text.split()
    assert "Des" in text and "t = 4" in text
    assert "warn the human of the weather" in text  # the robot's choice at s2.0' is on its edge


def test_the_hiking_graph_as_png(tmp_path):
    out = tmp_path / "hiking.png"
    assert main(["graph", str(HIKING), "-o", str(out)]) == 0
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    width, height = struct.unpack(">II", data[16:24])
    assert 800 < width < 6000 and 400 < height < 4000
    assert len(data) > 30_000


def test_dot_and_a_counterexample_trace(tmp_path, capsys):
    trace = tmp_path / "hail.json"
    assert main(["check", str(HIKING), "--policy", "hirr", "--checker", "explicit", "--trace-out", str(trace),
                 "--property", "!(!did(warn) U (outside(user) & current_weather(hail)))"]) == 1
    dot = tmp_path / "hail.dot"
    assert main(["graph", str(HIKING), "--trace", str(trace), "-o", str(dot)]) == 0
    text = dot.read_text()
    assert text.startswith('digraph "hiking: counterexample trace"')
    assert "rank=same" in text and 'label="gather(water_bottle)"' in text and "style=dashed" in text
    for s in json.loads(trace.read_text())["steps"]:
        if s["name"]:
            assert f'label="{s["name"]}\\n' in text
    svg = tmp_path / "hail.svg"
    assert main(["graph", str(HIKING), "--trace", str(trace), "-o", str(svg)]) == 0
    assert "gather(water_bottle)" in svg_texts(svg)


def test_the_colour_scale_is_fixed():
    assert des_colour(Fraction(0)) == "#d73027"
    assert des_colour(Fraction(1, 2)) == "#fee08b"
    assert des_colour(Fraction(1)) == "#1a9850"


@pytest.mark.parametrize("argv, message", [
    (["-o", "x.gif"], "cannot tell the format"),
    (["-o", "x.svg", "--run", "nope"], "no observed run labelled 'nope'"),
    (["-o", "x.svg", "--run", "table4", "--trace", "t.json"], "either an observed run"),
    (["-o", "x.svg", "--trace", "missing.json"], "missing.json: no such file"),
    (["-o", "x.svg", "--state", "s9"], "unknown state"),
    (["-o", "nodir/x.svg"], "does not exist"),
])
def test_graph_bad_input(tmp_path, monkeypatch, argv, message, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["graph", str(HIKING), *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not list(tmp_path.glob("x.*"))


def test_graph_bad_trace_files(tmp_path, capsys):
    cases = {"{": "not valid JSON", '{"format": "x"}': "expected a trace file",
             '{"format": "proactive-logic/trace@1", "steps": []}': "steps",
             '{"format": "proactive-logic/trace@1", "steps": [{"atoms": ["flying(user)"]}]}': "unknown atom 'flying(user)'",
             '{"format": "proactive-logic/trace@1", "steps": [{"atoms": 3}]}': "steps[0].atoms"}
    for text, message in cases.items():
        f = tmp_path / "t.json"
        f.write_text(text)
        assert main(["graph", str(HIKING), "--trace", str(f), "-o", str(tmp_path / "x.svg")]) == 2
        err = capsys.readouterr().err
        assert message in err and str(f) in err and err.count("\n") == 1


def test_written_files_get_the_usual_permissions(tmp_path):
    import os

    out = tmp_path / "hiking.dot"
    assert main(["graph", str(HIKING), "-o", str(out)]) == 0
    mask = os.umask(0)
    os.umask(mask)
    assert out.stat().st_mode & 0o777 == 0o666 & ~mask


def test_a_trace_that_the_scenario_cannot_take_is_refused(tmp_path, capsys):
    trace = tmp_path / "hail.json"
    assert main(["check", str(HIKING), "--policy", "none", "--trace-out", str(trace),
                 "--property", "G !(outside(user) & current_weather(hail))"]) == 1
    data = json.loads(trace.read_text())
    broken = dict(data, steps=data["steps"][::-1])
    bad = tmp_path / "reversed.json"
    bad.write_text(json.dumps(broken))
    assert main(["graph", str(HIKING), "--trace", str(bad), "-o", str(tmp_path / "x.svg")]) == 2
    assert "steps[1]: not a free-run successor" in capsys.readouterr().err
    skipped = dict(data, steps=[data["steps"][0], data["steps"][-1]])
    bad.write_text(json.dumps(skipped))
    assert main(["graph", str(HIKING), "--trace", str(bad), "-o", str(tmp_path / "x.svg")]) == 2
    two = dict(data, steps=[dict(data["steps"][0], atoms=data["steps"][0]["atoms"] + ["time(3)"])])
    bad.write_text(json.dumps(two))
    assert main(["graph", str(HIKING), "--trace", str(bad), "-o", str(tmp_path / "x.svg")]) == 2
    assert "exactly one time(t) atom, found 2" in capsys.readouterr().err
    assert not (tmp_path / "x.svg").exists()


def test_explicit_systems_cycles_and_the_start(tmp_path, capsys):
    system = tmp_path / "cyc.json"
    system.write_text(json.dumps({
        "format": "proactive-logic/explicit-system@1",
        "states": {"a": {"atoms": ["p"], "des": "1"}, "b": {"atoms": ["q"], "des": "0.2"}, "c": {"atoms": ["p", "q"], "des": "0.5"}},
        "free_run": {"a": ["b"], "b": ["c", "b"], "c": ["a"]}, "actions": {"fix": {"b": ["a"]}}, "horizon": 1}))
    trace = tmp_path / "t.json"
    assert main(["check", str(system), "--state", "a", "--policy", "eqm", "--property", "G des > 0.5",
                 "--horizon", "3", "--trace-out", str(trace)]) == 1
    out = tmp_path / "cyc.svg"
    assert main(["graph", str(system), "--trace", str(trace), "-o", str(out)]) == 0  # no --state needed
    assert {"a", "b", "c"} <= set(svg_texts(out).split())
    assert main(["graph", str(system), "-o", str(tmp_path / "free.png")]) == 2
    assert "give the start state with --state" in capsys.readouterr().err
    assert main(["graph", str(system), "--state", "a", "-o", str(tmp_path / "free.dot")]) == 0
    dot = (tmp_path / "free.dot").read_text()
    assert dot.count(" -> ") == 4  # a->b, b->b, b->c, c->a
    assert main(["graph", str(HIKING), "--run", "table4", "--state", "s2.0", "-o", str(tmp_path / "y.svg")]) == 2
    assert main(["graph", str(system), "--run", "table4", "-o", str(tmp_path / "y.svg")]) == 2
    assert "observed runs are a scenario's" in capsys.readouterr().err


def test_the_last_state_of_a_run_shows_the_robots_choice(tmp_path):
    out = tmp_path / "t4.dot"
    assert main(["graph", str(HIKING), "--run", "table4", "-o", str(out)]) == 0
    text = out.read_text()
    assert text.count("warn the human of the weather") == 2  # at s2.0' and, to its result, at s3.0
