"""The kitchen case of issue 31 (examples/cooking): the answers read right."""

from __future__ import annotations

import json

from proactive_logic import api
from proactive_logic.cli import main


def test_every_expectation_of_its_properties_holds(capsys):
    assert main(["check", "cooking", "--all", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["all_as_expected"]


def test_the_natural_name_of_the_robots_action_is_the_one_it_did():
    # EqM records the scheme turn_off; the PDDL action is turn_off_stove: either name means it
    by_pddl = api.check("cooking", "G ((water_boiling & stove_on & !soup_ready) -> did(turn_off_stove))", "eqm")
    by_scheme = api.check("cooking", "G ((water_boiling & stove_on & !soup_ready) -> did(turn_off))", "eqm")
    assert by_pddl.holds and by_scheme.holds


def test_explain_shows_the_tie_that_defers_turning_the_stove_off(capsys):
    x = api.explain("cooking", "stove-on", mode="eqm")
    chosen, beaten = x.chosen[0], x.beaten[0]
    assert (chosen.action, chosen.kind, chosen.k) == ("turn_off", 3, 1) and beaten.action == "turn_off"
    assert chosen.degree == beaten.degree and x.decided_by.startswith("a tie in degree (0.7), broken by the lower type")
    assert main(["explain", "cooking", "--state", "stove-on", "--mode", "eqm"]) == 0
    assert "over: Opp_4(turn_off, s, 1) = 0.7 [eqm], chosen by a tie" in " ".join(capsys.readouterr().out.split())


def test_a_goal_only_the_free_run_reaches_is_said_in_one_line(tmp_path, capsys):
    """HIRR's planner does not see the free-run: water boiling is the stove's doing."""
    import shutil

    from conftest import ROOT

    shutil.copytree(ROOT / "examples" / "cooking", tmp_path / "tea")
    toml = tmp_path / "tea" / "scenario.toml"
    toml.write_text(toml.read_text().replace('soup = ["soup_ready"]', 'soup = ["soup_ready"]\ntea = ["water_boiling"]'))
    assert main(["run", str(tmp_path / "tea"), "--mode", "hirr"]) == 0
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "goal tea needs water_boiling, which only the free-run makes (water_boils)" in err
    assert main(["run", "cooking", "--mode", "hirr"]) == 0 and capsys.readouterr().err == ""


def test_pictures_that_scale(tmp_path, capsys):
    """--depth, --around, --only-trace and the default cap (issue 31 item 4)."""
    from proactive_logic.picture.overlays import trace_overlay
    from proactive_logic.picture.scene import build_scene
    from proactive_logic.scenario.loading import load

    cooking = load("cooking")
    system, start = cooking.system, cooking.state("start")
    whole = build_scene(system, start, "t")
    near = build_scene(system, start, "t", depth_limit=1)
    assert len(near.nodes) == 3 < len(whole.nodes) and not near.dead_ends      # cut short, not dead ends
    capped = build_scene(system, start, "t", drawn=6)
    assert len(capped.nodes) == 6 and f"(6 of {len(whole.nodes)} states drawn" in capped.title
    trace = tmp_path / "t.json"
    assert main(["check", "cooking", "--policy", "eqm", "--state", "stove-on", "--property",
                 "G (stove_on -> did(turn_off))", "--trace-out", str(trace)]) == 1
    overlay, title = trace_overlay(str(trace), system)
    alone = build_scene(system, overlay[0].state, "t", overlay, title, only_overlay=True)
    framed = {n.key for n in alone.nodes if n.overlaid}
    assert framed == {s for step in overlay for s in (step.state, step.next) if s is not None}
    assert len(alone.nodes) == len({s for step in overlay for s in (step.state, step.outcome, step.next) if s})
    capsys.readouterr()
    assert main(["graph", "cooking", "--around", "boiling", "--depth", "1", "-o", str(tmp_path / "a.svg")]) == 0
    assert main(["graph", "cooking", "--only-trace", "-o", str(tmp_path / "b.svg")]) == 2
    assert "--only-trace: works with --run or --trace" in capsys.readouterr().err


def test_a_takeover_of_a_schemes_action_is_said_in_the_schemes_words(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")
    assert main(["run", "cooking", "--mode", "hirr"]) == 0
    assert "| hand the person the knife now" in capsys.readouterr().out   # take(knife) is the scheme hand's action
