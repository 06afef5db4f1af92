"""Early integration (docs/early-integration.md): each definition of the
intention-aware system Sigma_I, how it reduces, the engines on it, the
scenario keys it reads, and the properties on which it differs from the
paper's late integration."""

from __future__ import annotations

import json
import shutil
from fractions import Fraction

import pytest
from hypothesis import given, settings, strategies as st

from conftest import ROOT
from proactive_logic.cli import main
from proactive_logic.engines.reference import ReferenceEngine
from proactive_logic.errors import InputError
from proactive_logic.model.des_change import DES_CHANGE_MODES, DesChange
from proactive_logic.pipeline.decision import Pipeline
from proactive_logic.pipeline.early import Intention, IntentionModel, help_action
from proactive_logic.scenario.loading import load
from proactive_logic.verify.crosscheck import crosscheck_early
from proactive_logic.vocabulary import Source
from registry import TRACING_CHECKERS, EVERY_ENGINE  # noqa: E402

EXAMPLES = ROOT / "examples"
SCENARIOS = ("hiking", "hiking-sun-clouds", "hiking-dirty-dishes", "errand", "medication")


@pytest.fixture(scope="module")
def pipelines():
    found = {}
    for name in SCENARIOS:
        loaded = load(EXAMPLES / name)
        found[name] = (loaded, Pipeline(loaded.scenario, loaded.system))
    return found


def _rows(opportunities):
    return {(o.kind, o.action, o.k, o.degree) for o in opportunities}


# -- how it reduces ------------------------------------------------------------------------------
@pytest.mark.parametrize("name", SCENARIOS)
def test_without_an_intention_the_early_pool_is_eqms(pipelines, name):
    loaded, pipeline = pipelines[name]
    seen = 0
    for state_name in loaded.scenario.states:
        state = loaded.state(state_name)
        K = loaded.scenario.lookahead
        early = pipeline.decide(state, "early", K)
        if early.recognition.intention is not None:
            continue
        seen += 1
        plain = ReferenceEngine(loaded.system).evaluate(state, K)
        assert early.model.actions == loaded.system.actions and early.lookahead == K
        assert early.model.successors(state) == loaded.system.successors(state)
        assert _rows(early.opportunities) == _rows(plain.opportunities), state_name
        assert early.eq == plain.eq and early.chosen == plain.chosen
    assert seen > 0


@pytest.mark.parametrize("name", SCENARIOS[:4])
def test_the_help_at_the_state_is_algorithm_3s_opportunity(pipelines, name):
    loaded, pipeline = pipelines[name]
    checked = 0
    for state_name in loaded.scenario.states:
        state = loaded.state(state_name)
        early = pipeline.decide(state, "early", loaded.scenario.lookahead)
        late = pipeline.decide(state, "integrated", loaded.scenario.lookahead)
        late_hirr = [o for o in late.opportunities if o.source == Source.HIRR]
        early_hirr = [o for o in early.opportunities if o.source == Source.HIRR and o.kind == 0]
        assert [(o.action, o.degree) for o in early_hirr] == [(o.action, o.degree) for o in late_hirr], state_name
        checked += bool(late_hirr)
    assert checked > 0


# -- the definitions ---------------------------------------------------------------------------
def test_the_free_run_keeps_the_branches_that_follow_the_plan(pipelines):
    loaded, pipeline = pipelines["errand"]
    for state_name, kept in (("with-bag", "at(shop)"), ("with-gloves", "at(garden)")):
        state = loaded.state(state_name)
        model = pipeline.decide(state, "early", 2).model
        both = loaded.system.successors(state)
        assert {place for s in both for place in ("at(shop)", "at(garden)") if place in s} == {"at(shop)", "at(garden)"}
        assert model.successors(state) == frozenset(s for s in both if kept in s)


def test_no_branch_following_the_plan_keeps_every_branch(pipelines):
    loaded, pipeline = pipelines["hiking"]
    system = loaded.system
    state = loaded.state("s1.0")
    recognition = pipeline.recognize(state)[0]
    intention = Intention.of(loaded.scenario.pddl, state, recognition)
    # a plan of one step the free-run never offers at time 1: every choice is kept
    only_water = Intention(intention.goal, ("gather(water_bottle)",), intention.deltas[:1])
    assert "gather(water_bottle)" not in {a for _, steps in system.labelled_successors(state) for a in steps}
    model = IntentionModel(system, state, (only_water,), 2, loaded.scenario.des_change)
    assert model.successors(state) == system.successors(state)
    # a plan that is done: every choice too, and no help
    done = Intention(intention.goal, (), ())
    model = IntentionModel(system, state, (done,), 2, loaded.scenario.des_change)
    assert model.successors(state) == system.successors(state) and model.results(help_action(done), state) is None


def test_a_step_counts_as_done_whoever_did_it_and_in_any_order(pipelines):
    loaded, pipeline = pipelines["hiking"]
    state = loaded.state("s1.0")
    intention = Intention.of(loaded.scenario.pddl, state, pipeline.recognize(state)[0])
    assert set(intention.plan) == {"gather(compass)", "gather(water_bottle)", "leave_home"}
    assert intention.pending(state) == (0, 1, 2)
    compass_first = state | {"gathered(compass)"}     # the free-run's order, not the planner's
    assert [intention.plan[j] for j in intention.pending(compass_first)] == [
        a for a in intention.plan if a != "gather(compass)"]
    assert intention.pending(compass_first | {"gathered(water_bottle)", "outside(user)"}) == ()


def test_des_is_changed_on_the_predicted_states_and_the_help_results(pipelines):
    loaded, pipeline = pipelines["errand"]
    state = loaded.state("with-bag")
    decision = pipeline.decide(state, "early", 2)
    model, change = decision.model, loaded.scenario.des_change
    system = loaded.system
    assert state in model.predicted and model.des(state) == change.decrease(system.des(state)) == Fraction(1, 2)
    (helped,) = model.results(help_action(model.intention), state)
    assert helped == decision.proposal.result and helped in model.helped
    assert model.des(helped) == change.increase(system.des(helped))
    shop = loaded.state("at-shop")          # the plan is done there: its own Des
    assert shop in model.successors(state) and shop not in model.predicted and model.des(shop) == system.des(shop)
    garden = loaded.state("in-garden")      # pruned, never predicted: its own Des
    assert garden not in model.predicted and model.des(garden) == system.des(garden)
    assert state not in model.helped
    # every Des_I value is over the denominator the engines are told
    D = model.des_denominator()
    assert all((model.des(s) * D).denominator == 1 for s in (state, helped, shop, garden))


def test_the_look_ahead_follows_the_plan_at_most_the_bound(pipelines, tmp_path):
    loaded, pipeline = pipelines["hiking"]
    assert loaded.scenario.plan_lookahead and loaded.scenario.max_lookahead == 4     # the clock's steps
    ks = {n: pipeline.decide(loaded.state(n), "early", 2).lookahead for n in ("s0", "s1.0", "s2.0'", "s3.0")}
    assert ks == {"s0": 2, "s1.0": 3, "s2.0'": 1, "s3.0": 1}     # no intention at s0: the scenario's K
    directory = tmp_path / "bounded"
    shutil.copytree(EXAMPLES / "hiking", directory)
    text = (directory / "scenario.toml").read_text()
    (directory / "scenario.toml").write_text(text.replace('lookahead = "plan"', 'lookahead = "plan"\nmax_lookahead = 2'))
    bounded = load(directory)
    assert Pipeline(bounded.scenario, bounded.system).decide(bounded.state("s1.0"), "early", 2).lookahead == 2


# -- the engines on Sigma_I ------------------------------------------------------------------------
@pytest.mark.parametrize("name", SCENARIOS)
def test_every_engine_gives_the_same_early_pool(pipelines, name):
    loaded, pipeline = pipelines[name]
    report = crosscheck_early(pipeline, list(EVERY_ENGINE), loaded.all_states(),
                              loaded.scenario.lookahead, pipeline.engine.conventions, None)
    assert report.states == len(loaded.scenario.states) and report.quantities > 0
    assert report.mismatches == []


@settings(max_examples=12, deadline=None)
@given(mode=st.sampled_from(DES_CHANGE_MODES), effect=st.fractions(0, 1, max_denominator=7),
       values=st.lists(st.fractions(0, 1, max_denominator=9), min_size=2, max_size=2))
def test_every_engine_agrees_on_random_changes_of_des(tmp_path_factory, mode, effect, values):
    directory = tmp_path_factory.mktemp("errand")
    shutil.copytree(EXAMPLES / "errand", directory, dirs_exist_ok=True)
    text = (directory / "scenario.toml").read_text()
    text = text.replace('des_change = "clamp"\neffect = "1/2"', f'des_change = "{mode}"\neffect = "{effect}"')
    text = text.replace('des = "1/5"', f'des = "{values[0]}"').replace('des = "7/10"', f'des = "{values[1]}"')
    (directory / "scenario.toml").write_text(text)
    loaded = load(directory)
    assert loaded.scenario.des_change == DesChange(mode, effect)
    pipeline = Pipeline(loaded.scenario, loaded.system)
    report = crosscheck_early(pipeline, ["reference", "asp", "smt"], loaded.all_states(), 2,
                              pipeline.engine.conventions, None)
    assert report.mismatches == []


def test_crosscheck_mode_early_on_the_command_line(capsys):
    assert main(["crosscheck", str(EXAMPLES / "hiking"), "--mode", "early", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["engines"] == ["reference", "asp", "smt"] and report["mismatches"] == [] and report["states"] == 13


# -- the command line ------------------------------------------------------------------------------
def test_run_mode_early_json(capsys):
    assert main(["run", str(EXAMPLES / "hiking"), "--mode", "early", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["mode"] == "early"
    steps = {s["label"]: s for s in document["steps"]}
    assert steps["s1.0"]["intention"]["goal"] == "hiking" and steps["s1.0"]["lookahead"] == 3
    assert steps["s0"]["intention"] is None and steps["s0"]["lookahead"] == 2
    assert steps["s1.0"]["chosen"]["action"] == "warn"           # the plan's K = 3 sees the hail at time 4
    hirr = [o for o in steps["s1.0"]["opportunities"] if o["source"] == "hirr"]
    assert {"type": 0, "action": "gather(water_bottle)", "k": 0, "degree": "0.5", "source": "hirr"} in hirr
    assert any(o["action"] == "hirr(hiking)" and o["type"] in (1, 2, 3, 4) for o in hirr)   # deferred help keeps h's name


def test_run_without_mode_runs_the_papers_three(capsys):
    assert main(["run", str(EXAMPLES / "hiking"), "--json"]) == 0
    assert [m["mode"] for m in json.loads(capsys.readouterr().out)["modes"]] == ["hirr", "eqm", "integrated"]


def test_the_tables_say_how_k_follows_the_plan(capsys):
    assert main(["run", str(EXAMPLES / "hiking"), "--mode", "early"]) == 0
    out = capsys.readouterr().out
    assert "K = the remaining plan's length, at most 4 (2 without an intention)" in " ".join(out.split())
    assert "| K |" in out.replace("  ", " ") or " K " in out.splitlines()[1]


def test_graph_of_an_early_run(tmp_path):
    target = tmp_path / "early.svg"
    assert main(["graph", str(EXAMPLES / "hiking"), "--run", "early", "-o", str(target)]) == 0
    text = target.read_text()
    assert "mode early" in text and "warn the human" in text


# -- the errand: the robot's choice in each situation ----------------------------------------------------
ERRAND_CHOICES = {
    # state: (integrated, early), as examples/errand/README.md tabulates them
    "morning": (None, None),
    "with-bag": ("stop", "tell(go_to(shop))"),
    "with-gloves": ("stop", "stop"),
    "in-garden": ("stop", "stop"),
}


@pytest.mark.parametrize("state_name", sorted(ERRAND_CHOICES))
def test_the_errand_choices(pipelines, state_name):
    loaded, pipeline = pipelines["errand"]
    got = []
    for mode in ("integrated", "early"):
        chosen = pipeline.decide(loaded.state(state_name), mode, 2).chosen
        got.append(None if chosen is None else chosen.action)
        assert chosen is None or chosen.acts_in == 0          # every choice here acts now
    assert tuple(got) == ERRAND_CHOICES[state_name]


# -- where the modes differ: the properties files, both checkers -------------------------------------------
@pytest.mark.parametrize("name", SCENARIOS[:4])
@pytest.mark.parametrize("checker", TRACING_CHECKERS)
def test_the_properties_hold_or_fail_as_expected_in_every_mode(capsys, name, checker):
    assert main(["check", str(EXAMPLES / name), "--all", "--checker", checker, "--json"]) == 0
    checks = json.loads(capsys.readouterr().out)["checks"]
    assert all(c["as_expected"] for c in checks)
    by_entry: dict = {}
    for c in checks:
        scope = c["length"] if c["scope"]["kind"] == "bounded" else "unbounded"
        by_entry.setdefault((c["property"], c["lookahead"], scope, c["start"]), {})[c["policy"]] = c["verdict"]
    differing = [e for e, v in by_entry.items() if {"integrated", "early"} <= set(v) and v["integrated"] != v["early"]]
    assert differing, f"{name}: no entry separates integrated and early"


def test_check_policy_early_all(capsys):
    assert main(["check", str(EXAMPLES / "hiking"), "--policy", "early", "--all"]) == 0
    out = capsys.readouterr().out
    assert "all as expected" in out and "early: K is the look-ahead where no intention is recognised" in " ".join(out.split())


# -- the scenario keys ------------------------------------------------------------------------------------
BAD_KEYS = [
    ('human = ["gather(backpack)", ""]', 'human = ["gather(backpack)"]', "free_run.first_gather.human",
     "one human action per branch"),
    ('human = ["gather(backpack)", ""]', 'human = ["bring(backpack)", ""]', "free_run.first_gather.human[0]",
     "not a human action"),
    ('human = ["gather(backpack)", ""]', 'human = ["gather(?o)", ""]', "free_run.first_gather.human[0]",
     "not bound by the condition"),
    ('human = ["gather(backpack)", ""]', 'human = ["gather(umbrella)", ""]', "free_run.first_gather.human[0]",
     "unknown object"),
    ('human = ["gather(backpack)", ""]', 'human = ["gather", ""]', "free_run.first_gather.human[0]", "takes 1"),
    ('human = ["gather(backpack)", ""]', 'human = ["!gather(backpack)", ""]', "free_run.first_gather.human[0]",
     "expected a human action"),
    ('lookahead = "plan"', 'lookahead = "soon"', "eqm.lookahead", 'or "plan"'),
    ('lookahead = "plan"', "lookahead = 3", "eqm.lookahead", "differs from the top-level"),
    ('lookahead = "plan"', "lookahead = 2\nmax_lookahead = 3", "eqm.max_lookahead", "needs [eqm]"),
    ('lookahead = "plan"', 'lookahead = "plan"\nmax_lookahead = -1', "eqm.max_lookahead", ""),
    ('lookahead = "plan"', 'lookahead = "plan"\nsoon = 1', "eqm.soon", "unknown key"),
]


@pytest.mark.parametrize("old, new, place, problem", BAD_KEYS)
def test_bad_early_keys_are_one_line(tmp_path, capsys, old, new, place, problem):
    directory = tmp_path / "hiking"
    shutil.copytree(EXAMPLES / "hiking", directory)
    text = (directory / "scenario.toml").read_text()
    assert old in text
    (directory / "scenario.toml").write_text(text.replace(old, new, 1))
    with pytest.raises(InputError) as error:
        load(directory)
    assert error.value.place == place and problem in error.value.problem
    assert main(["run", str(directory), "--mode", "early"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and place in err and "Traceback" not in err


def test_a_scheme_named_like_the_help_is_refused(tmp_path):
    directory = tmp_path / "errand"
    shutil.copytree(EXAMPLES / "errand", directory)
    text = (directory / "scenario.toml").read_text()
    (directory / "scenario.toml").write_text(text.replace("[schemes.stop]", '[schemes."hirr(shopping)"]')
                                             .replace("did(stop)", "did(x)"))
    loaded = load(directory)
    pipeline = Pipeline(loaded.scenario, loaded.system)
    with pytest.raises(Exception, match="the name of HIRR's help"):
        pipeline.decide(loaded.state("with-bag"), "early", 2)


def test_a_later_step_may_undo_an_earlier_ones_effect():
    # pick_key adds holding, unlock deletes it: once unlocked, the key in hand is no longer expected
    loaded = load(ROOT / "tests" / "data" / "early" / "door")
    pipeline = Pipeline(loaded.scenario, loaded.system)
    start = loaded.state("s0")
    model = pipeline.decide(start, "early", 3).model
    assert model.intention.plan == ("pick_key", "unlock", "leave")
    opened = frozenset({"unlocked", "time(2)"})
    assert model.next_step(opened) == "leave" and model.pending(opened) == (frozenset({"leave"}),)
    assert model.results(help_action(model.intention), opened) == frozenset({opened | {"out"}})
    out = frozenset({"unlocked", "out", "time(3)"})
    assert model.pending(out) == (frozenset(),) and out not in model.predicted
    assert model.des(out) == loaded.system.des(out)        # the plan is done there: its own Des
    holding = frozenset({"holding", "time(1)"})
    assert model.next_step(holding) == "unlock"
