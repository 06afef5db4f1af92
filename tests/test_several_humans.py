"""Several humans (docs/several-humans.md): per-human actions and goals, each
one's intention or a collective one, a fused Des, the pool for every human,
intends(human, goal), and the two examples' choices in each situation."""

from __future__ import annotations

import json
import shutil
from fractions import Fraction

import pytest
from hypothesis import given, settings, strategies as st

from conftest import ROOT
from proactive_logic.cli import main
from proactive_logic.engines.protocol import make_engine, supports
from proactive_logic.errors import InputError
from proactive_logic.ltlf.syntax import parse
from proactive_logic.loop.check import check
from proactive_logic.loop.closed_loop import Policy, loop_of
from proactive_logic.pipeline.decision import Pipeline
from proactive_logic.scenario.loading import load
from proactive_logic.verify.crosscheck import crosscheck, crosscheck_early
from proactive_logic.vocabulary import EngineName, Source
from registry import TRACING_CHECKERS, EVERY_ENGINE  # noqa: E402

EXAMPLES = ROOT / "examples"
HIKERS = EXAMPLES / "two-hikers"
TOGETHER = EXAMPLES / "breakfast-together"


@pytest.fixture(scope="module")
def hikers():
    loaded = load(HIKERS)
    return loaded, Pipeline(loaded.scenario, loaded.system)


@pytest.fixture(scope="module")
def together():
    loaded = load(TOGETHER)
    return loaded, Pipeline(loaded.scenario, loaded.system)


def _copy(tmp_path, source, edit):
    directory = tmp_path / source.name
    shutil.copytree(source, directory)
    text = (directory / "scenario.toml").read_text()
    (directory / "scenario.toml").write_text(edit(text))
    return directory


# -- the model ------------------------------------------------------------------------------------
def test_each_human_has_their_actions_and_goals(hikers):
    scenario = hikers[0].scenario
    assert [(h.name, h.actions, [g.name for g in h.goals]) for h in scenario.humans] == [
        ("ann", ("ann_take", "ann_leave"), ["hiking", "shopping"]),
        ("ben", ("ben_take", "ben_leave"), ["fishing", "reading"])]
    assert scenario.several_humans and not scenario.collaboration


def test_a_single_human_scenario_has_one_human_named_human():
    scenario = load(EXAMPLES / "hiking").scenario
    assert [h.name for h in scenario.humans] == ["human"] and not scenario.several_humans


def test_each_intention_is_recognised_from_that_humans_actions(hikers):
    loaded, pipeline = hikers
    d = pipeline.decide(loaded.state("hike-and-fish"), "hirr", 2)
    assert d.intentions() == {"ann": "hiking", "ben": "fishing"}
    assert d.recognitions["ann"].plan == ("ann_take(map)", "ann_leave")
    assert d.recognitions["ben"].plan == ("ben_take(bait)", "ben_leave")
    # one Algorithm 3 opportunity per human, each naming whom it serves
    hirr = sorted((o.human, o.action) for o in d.opportunities if o.source == Source.HIRR)
    assert hirr == [("ann", "ann_take(map)"), ("ben", "ben_take(bait)")]
    assert pipeline.decide(loaded.state("morning"), "hirr", 2).intentions() == {"ann": None, "ben": None}


def test_the_collective_intention_needs_all_their_actions(together, tmp_path):
    loaded, pipeline = together
    d = pipeline.decide(loaded.state("eggs-on"), "hirr", 1)
    assert d.intentions() == {"ann": "full_breakfast", "ben": "full_breakfast"}
    (party,) = d.recognitions
    assert party == "ann+ben"
    assert set(d.recognitions[party].plan) in ({"ann_make(coffee)", "ben_set_table"}, {"ann_make(coffee)", "ann_set_table"})
    # the same goals pursued separately: Ben cannot finish either breakfast alone (the drinks are Ann's),
    # so HIRR finds no intention for him; Ann can finish the full breakfast herself
    def separately(text):
        goals = text[text.index("[goals]"):text.index("# ------------------------------------------------------------ named states")]
        per_human = goals.replace("[goals]", "[goals.ann]") + goals.replace("[goals]", "[goals.ben]")
        return text.replace("collaboration = true ", "collaboration = false").replace(goals, per_human)
    alone = load(_copy(tmp_path, TOGETHER, separately))
    assert alone.scenario.several_humans and not alone.scenario.collaboration
    d = Pipeline(alone.scenario, alone.system).decide(alone.state("eggs-on"), "hirr", 1)
    assert d.intentions() == {"ann": "full_breakfast", "ben": None}
    assert all(p.status.name == "UNSOLVABLE" for p in d.recognitions["ben"].plans)


FUSED = {  # (ann's Des, ben's Des) -> Des, per fuse
    "min": lambda a, b: min(a, b),
    "mean": lambda a, b: (a + b) / 2,
    "weighted": lambda a, b: Fraction(1, 3) * a + Fraction(2, 3) * b,
}


@pytest.mark.parametrize("fuse", sorted(FUSED))
def test_des_is_fused_from_each_humans_rules(tmp_path, fuse):
    def edit(text):
        weights = '\nweights = { ann = "1/3", ben = "2/3" }' if fuse == "weighted" else ""
        return text.replace('fuse = "min"', f'fuse = "{fuse}"{weights}')
    loaded = load(_copy(tmp_path, HIKERS, edit))
    system = loaded.system
    storm_out = frozenset({"time(3)", "storm", "carries(ann,boots)", "carries(ann,map)", "out(ann)", "carries(ben,rod)"})
    alarm = frozenset({"time(2)", "warned(ben)", "carries(ben,rod)"})
    both = frozenset({"time(3)", "storm", "carries(ann,boots)", "out(ann)", "warned(ben)"})
    assert system.des(storm_out) == FUSED[fuse](Fraction(1, 10), Fraction(1))
    assert system.des(alarm) == FUSED[fuse](Fraction(1), Fraction(1, 2))
    assert system.des(both) == FUSED[fuse](Fraction(1, 10), Fraction(1))    # a storm: no false alarm for ben
    D = system.des_denominator()
    assert all((system.des(s) * D).denominator == 1 for s in (storm_out, alarm, both))


@settings(max_examples=8, deadline=None)
@given(fuse=st.sampled_from(sorted(FUSED)), weight=st.fractions(0, 1, max_denominator=6),
       values=st.lists(st.fractions(0, 1, max_denominator=8), min_size=3, max_size=3))
def test_every_engine_agrees_on_a_fused_des(tmp_path_factory, fuse, weight, values):
    directory = tmp_path_factory.mktemp("hikers") / "two-hikers"
    shutil.copytree(HIKERS, directory)
    text = (directory / "scenario.toml").read_text()
    weights = f'\nweights = {{ ann = "{weight}", ben = "{1 - weight}" }}' if fuse == "weighted" else ""
    text = text.replace('fuse = "min"', f'fuse = "{fuse}"{weights}')
    for rule, value in zip(("ann_in_the_storm", "ann_false_alarm", "ben_false_alarm"), values):
        head, rest = text.split(f'name = "{rule}"', 1)
        before, after = rest.split("des = ", 1)
        text = head + f'name = "{rule}"' + before + f'des = "{value}"' + after.split("\n", 1)[1].join(["\n", ""])
    (directory / "scenario.toml").write_text(text)
    loaded = load(directory)
    states = loaded.all_states()
    engines = [make_engine(n, loaded.system) for n in EVERY_ENGINE]
    assert crosscheck(loaded.system, engines, states, 2).mismatches == []
    pipeline = Pipeline(loaded.scenario, loaded.system)
    assert crosscheck_early(pipeline, ["reference", "asp", "smt"], states, 2, pipeline.engine.conventions,
                            None).mismatches == []


def test_the_factored_encoding_refuses_a_fused_des_in_one_line(hikers, capsys):
    assert supports(EngineName.ASP_FACTORED, hikers[0].system) is not None
    assert main(["opps", str(HIKERS), "--engine", "asp", "--asp-encoding", "factored"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "fused" in err
    assert main(["crosscheck", str(HIKERS), "--json"]) == 0          # asp-factored left out by default
    assert json.loads(capsys.readouterr().out)["engines"] == ["reference", "asp", "smt"]


# -- JSON, tables, pictures ------------------------------------------------------------------------------
def test_run_json_gives_each_humans_intention(capsys):
    assert main(["run", str(HIKERS), "--mode", "integrated", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    step = {s["label"]: s for s in document["steps"]}["hike-and-fish"]
    assert "intention" not in step
    assert step["intentions"] == {
        "ann": {"goal": "hiking", "plan": ["ann_take(map)", "ann_leave"], "plan_lengths": {"hiking": 2, "shopping": 3}},
        "ben": {"goal": "fishing", "plan": ["ben_take(bait)", "ben_leave"], "plan_lengths": {"fishing": 2, "reading": 3}}}
    assert {o["human"] for o in step["opportunities"] if o["source"] == "hirr"} == {"ann", "ben"}
    assert all("human" not in o for o in step["opportunities"] if o["source"] == "eqm")


def test_run_json_gives_the_collective_intention(capsys):
    assert main(["run", str(TOGETHER), "--mode", "hirr", "--json"]) == 0
    step = {s["label"]: s for s in json.loads(capsys.readouterr().out)["steps"]}["eggs-on"]
    assert step["intentions"]["ann"] == step["intentions"]["ben"]
    assert step["intentions"]["ann"]["goal"] == "full_breakfast" and step["intentions"]["ann"]["collective"] == ["ann", "ben"]
    assert step["chosen"]["human"] == "ann+ben"


def test_single_human_json_is_unchanged(capsys):
    assert main(["run", str(EXAMPLES / "hiking"), "--mode", "integrated", "--json"]) == 0
    step = json.loads(capsys.readouterr().out)["steps"][1]
    assert "intentions" not in step and step["intention"]["goal"] == "hiking"
    assert all("human" not in o for o in step["opportunities"])


def test_tables_name_the_human_an_opportunity_serves(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")            # every cell on one line
    assert main(["run", str(HIKERS), "--mode", "hirr"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "ann: hiking" in out and "ben: fishing" in out
    assert "[ann]" in out and "[ben]" in out
    assert "take over ann's next step now: take map" in out and "tell ben they are ready to leave for fishing" in out


def test_pictures_name_the_human(tmp_path):
    target = tmp_path / "hikers.svg"
    assert main(["graph", str(HIKERS), "--run", "stormy-morning", "-o", str(target)]) == 0
    text = target.read_text()
    assert "ann" in text and "warn ann of the storm" in text


# -- the property language ------------------------------------------------------------------------------
def test_intends_a_human_a_goal_in_both_checkers(hikers):
    loaded = hikers[0]
    loop = loop_of(loaded, Policy("integrated", 2))
    start = loaded.state("morning")
    cases = {"F intends(ann, hiking)": False,                    # Ann may take her bag
             "F intends(hiking)": False,
             "G !intends(ben, hiking)": True,                    # nobody but Ann may hike
             "F (intends(ann, hiking) & intends(ben, fishing))": False,
             "G ((intends(ann, shopping) & intends(ben, fishing)) -> !did(warn(ann)))": True}
    for text, expected in cases.items():
        for checker in TRACING_CHECKERS:
            assert check(loop, start, parse(text), None, checker).holds == expected, (text, checker)


@pytest.mark.parametrize("formula, problem", [
    ("F intends(carl, hiking)", "unknown human 'carl' (the humans: ann, ben)"),
    ("F intends(ben, hiking)", "unknown goal (expected one of fishing, reading)"),
    ("F intends(ann, hiking, x)", "takes a goal, or a human and a goal"),
    ("F intends(ann, f(x,y))", "takes two names"),
    ("F intends(f(x,y), hiking)", "takes two names"),
])
def test_an_unknown_human_or_goal_is_one_line(capsys, formula, problem):
    assert main(["check", str(HIKERS), "--policy", "hirr", "--property", formula]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and problem in err


# -- the examples: the robot's choice in each situation ---------------------------------------------------
CHOICES = {
    # (scenario, state, mode): the action chosen, or None
    ("two-hikers", "morning", "integrated"): None,
    ("two-hikers", "hike-and-fish", "integrated"): "ann_take(map)",       # the warning ties at 0.5, the help's type wins
    ("two-hikers", "storm-coming", "integrated"): "warn(ann)",            # Opp_5 = 0.9
    ("two-hikers", "storm-coming", "hirr"): "tell(ben_leave)",            # ties: Ben's is the higher benefit
    ("two-hikers", "shops-and-book", "integrated"): "ann_take(list)",
    ("breakfast-together", "eggs-on", "integrated"): "ben_set_table",     # HIRR's help (0.5) beats the stove (2/15)
    ("breakfast-together", "eggs-on", "early"): "stove",                  # one Des_I: the stove first
    ("breakfast-together", "coffee-made", "integrated"): "stove",
}


@pytest.mark.parametrize("key", sorted(CHOICES, key=str))
def test_the_robots_choices(hikers, together, key):
    name, state, mode = key
    loaded, pipeline = hikers if name == "two-hikers" else together
    chosen = pipeline.decide(loaded.state(state), mode, loaded.scenario.lookahead).chosen
    assert (None if chosen is None else chosen.action) == CHOICES[key]


@pytest.mark.parametrize("name", ["two-hikers", "breakfast-together"])
@pytest.mark.parametrize("checker", TRACING_CHECKERS)
def test_the_properties_hold_or_fail_as_expected(capsys, name, checker):
    assert main(["check", str(EXAMPLES / name), "--all", "--checker", checker, "--json"]) == 0
    checks = json.loads(capsys.readouterr().out)["checks"]
    assert checks and all(c["as_expected"] for c in checks)
    assert any("intends(" in c["formula"] and "," in c["formula"].split("intends(")[1].split(")")[0] for c in checks)


# -- bad files ---------------------------------------------------------------------------------------------
BAD = [
    (HIKERS, '[agents]\nrobot', '[agents]\nhuman = ["ann_take"]\nrobot', "agents", "once"),
    (HIKERS, 'ben = ["ben_take", "ben_leave"]', 'ben = ["ben_fly"]', "agents.humans.ben[0]", "unknown PDDL action"),
    (HIKERS, "[goals.ben]", "[goals.carl]", "goals.carl", "per human"),
    (HIKERS, 'human = "ann"\nif = ["out(ann)"', 'human = "carl"\nif = ["out(ann)"', "desirability.rule.ann_in_the_storm.human",
     "unknown human 'carl'"),
    (HIKERS, 'fuse = "min"', 'fuse = "max"', "desirability.fuse", "expected one of min, mean, weighted"),
    (HIKERS, 'fuse = "min"', '', "desirability.fuse", "rules of single humans need fuse"),
    (HIKERS, 'fuse = "min"', 'fuse = "weighted"', "desirability.weights", "needs a weight per human"),
    (HIKERS, 'fuse = "min"', 'fuse = "weighted"\nweights = { ann = "1/2", ben = "1/3" }', "desirability.weights",
     "sum to 1"),
    (HIKERS, 'fuse = "min"', 'fuse = "weighted"\nweights = { ann = "3/2", ben = "-1/2" }', "desirability.weights.ann",
     ""),
    (HIKERS, 'fuse = "min"', 'fuse = "mean"\nweights = { ann = "1/2", ben = "1/2" }', "desirability.weights",
     'need fuse = "weighted"'),
    (HIKERS, '[hirr]\n', '[hirr]\ncollaboration = "yes"\n', "hirr.collaboration", "true or false"),
    (TOGETHER, "collaboration = true ", "collaboration = false", "goals.full_breakfast", "per human"),
    (HIKERS, 'ann = ["ann_take", "ann_leave"]', 'Ann = ["ann_take", "ann_leave"]', "agents.humans.Ann", "lower-case"),
    (HIKERS, 'ben = ["ben_take", "ben_leave"]', 'ben = ["ann_take", "ben_leave"]', "agents.humans.ben[0]",
     "also ann's"),
    (HIKERS, 'human = ["ann_take(boots)", "ann_take(bag)"]', 'human = ["ann_take(boots)", " "]',
     "free_run.ann_starts.human[1]", 'write ""'),
    (HIKERS, '[goals.ben]\nfishing', '[goals.ben.x]\nfishing', "goals.ben.x", "a goal is a list of literals"),
]


@pytest.mark.parametrize("source, old, new, place, problem", BAD, ids=[b[3] + ":" + b[4][:12] for b in BAD])
def test_bad_several_humans_files_are_one_line(tmp_path, capsys, source, old, new, place, problem):
    text = (source / "scenario.toml").read_text()
    assert old in text
    directory = _copy(tmp_path, source, lambda t: t.replace(old, new, 1))
    with pytest.raises(InputError) as error:
        load(directory)
    assert error.value.place == place and problem in error.value.problem, error.value
    assert main(["run", str(directory)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_collaboration_needs_several_humans(tmp_path):
    directory = _copy(tmp_path, EXAMPLES / "hiking", lambda t: t.replace('[hirr]\n', '[hirr]\ncollaboration = true\n'))
    with pytest.raises(InputError, match="collaboration needs several humans"):
        load(directory)


def test_each_human_is_observed_through_their_own_actions(tmp_path, hikers):
    from proactive_logic.hirr.recognition import observed_actions
    loaded, pipeline = hikers
    history = (loaded.state("morning"), loaded.state("hike-and-fish"))
    pddl = loaded.scenario.pddl
    assert [observed_actions(pddl, p.actions, history) for p in pipeline.parties] == [("ann_take(boots)",),
                                                                                       ("ben_take(rod)",)]
    directory = _copy(tmp_path, HIKERS, lambda t: t.replace('des_change = "clamp"', 'method = "cost-difference"\n'
                                                                                   'des_change = "clamp"'))
    costed = load(directory)
    d = Pipeline(costed.scenario, costed.system).decide(costed.state("hike-and-fish"), "hirr", 2, history)
    assert d.intentions() == {"ann": "hiking", "ben": "fishing"}


def test_a_single_human_may_have_a_name(tmp_path):
    # [agents.humans] with one entry: one human, whose name the property language uses
    def named(text):
        return text.replace('human = ["gather", "leave_object", "leave_home", "clean_dishes"]\n', "").replace(
            "[agents]\n", '[agents.humans]\nuser = ["gather", "leave_object", "leave_home", "clean_dishes"]\n\n[agents]\n', 1)
    loaded = load(_copy(tmp_path, EXAMPLES / "hiking", named))
    assert [h.name for h in loaded.scenario.humans] == ["user"] and not loaded.scenario.several_humans
    loop = loop_of(loaded, Policy("integrated", 2))
    for checker in TRACING_CHECKERS:
        assert check(loop, loaded.state("s0"), parse("G (intends(hiking) -> intends(user, hiking))"), None, checker).holds


def test_the_factored_encoding_is_refused_for_a_fused_des_everywhere(tmp_path, capsys):
    assert main(["export-facts", str(TOGETHER), "--encoding", "factored", "--state", "eggs-on",
                 "-o", str(tmp_path / "f.lp")]) == 2
    assert main(["crosscheck", str(HIKERS), "--engines", "reference,asp-factored"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and "--encoding" in err[0] and "--engines" in err[1] and not (tmp_path / "f.lp").exists()


def test_the_early_crosscheck_refuses_cost_difference(tmp_path, capsys):
    directory = _copy(tmp_path, HIKERS, lambda t: t.replace('des_change = "clamp"', 'method = "cost-difference"\n'
                                                                                   'des_change = "clamp"'))
    assert main(["crosscheck", str(directory), "--mode", "early"]) == 2
    assert "cost-difference" in capsys.readouterr().err
