"""The discussion section's two variants of the hiking scenario."""

from conftest import ROOT
from proactive_logic.scenario.loading import load
from proactive_logic.pipeline.decision import Pipeline


def pipeline(name):
    loaded = load(ROOT / "examples" / name)
    return loaded, Pipeline(loaded.scenario, loaded.system)


def test_sun_and_clouds_eqm_only_cleans_hirr_still_supports_the_hike():
    loaded, p = pipeline("hiking-sun-clouds")
    eqm = {n: p.decide(loaded.state(n), "eqm", 2).chosen for n in ("s0", "s1.0", "s2.0", "s3.0")}
    assert eqm["s1.0"].action == "clean" and eqm["s1.0"].k == 0
    assert eqm["s2.0"] is None and eqm["s3.0"] is None
    assert all(o is None or o.action == "clean" for o in eqm.values())
    hirr = {n: p.decide(loaded.state(n), "hirr", 2).chosen for n in ("s1.0", "s2.0'")}
    assert hirr["s1.0"].action == "gather(water_bottle)" and hirr["s2.0'"].action == "tell(leave_home)"


def test_dirtier_dishes_clean_beats_gather_at_s10():
    loaded, p = pipeline("hiking-dirty-dishes")
    d = p.decide(loaded.state("s1.0"), "integrated", 2)
    assert d.chosen.source == "eqm" and d.chosen.action == "clean" and d.chosen.k == 0
    hirr = [o for o in d.opportunities if o.source == "hirr"]
    assert len(hirr) == 1 and hirr[0].degree < d.chosen.degree


def test_the_base_scenario_is_unchanged(hiking, hiking_pipeline):
    d = hiking_pipeline.decide(hiking.state("s1.0"), "integrated", 2)
    assert d.chosen.source == "hirr"
