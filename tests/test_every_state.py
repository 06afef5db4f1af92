"""EqM at every state at once (engines/every_state.py, issue 34) is the reference engine at each state:
the same inferred opportunities in the same order, Eq and the choice, under every convention; and
``opps --all-states`` streams the same answer as the state-by-state engines."""

from __future__ import annotations

import json

import numpy as np
from hypothesis import HealthCheck, given, settings, strategies as st

from proactive_logic.cli import main
from proactive_logic.engines import arrays
from proactive_logic.engines.arrays import ArrayEngine
from proactive_logic.engines.every_state import EveryState
from proactive_logic.engines.reference import ReferenceEngine
from proactive_logic.io import explicit_json
from proactive_logic.io.explicit_json import dumps_explicit_system
from proactive_logic.model.conventions import NAMED
from strategies import explicit_systems


@settings(max_examples=150, deadline=None)
@given(system=explicit_systems(max_states=7, max_actions=3, max_horizon=3), K=st.integers(0, 4),
       conventions=st.sampled_from(sorted(NAMED)))
def test_every_state_at_once_is_the_reference_engine_at_each(system, K, conventions):
    c = NAMED[conventions]
    engine, reference = ArrayEngine(system, c), ReferenceEngine(system, c)
    every = EveryState(engine, K)
    names = list(system.states)
    d = engine.denominator
    for ranked in every.ranked(np.arange(len(names)), chunk=3):
        for i, s in enumerate(ranked.states.tolist()):
            a, b = int(ranked.offsets[i]), int(ranked.offsets[i + 1])
            got = [(every.indices[int(ranked.rows[j])][0], engine.actions[int(ranked.columns[j])],
                    every.indices[int(ranked.rows[j])][1], int(ranked.degrees[j]), int(ranked.benefits[j]))
                   for j in range(a, b)]
            expected = reference.evaluate(names[s], K)
            assert got == [(o.kind, o.action, o.k, o.degree * d, o.benefit * d) for o in expected.opportunities]


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(system=explicit_systems(max_states=6, max_actions=3, max_horizon=3), K=st.integers(0, 3))
def test_opps_all_states_streams_the_answer_of_the_state_by_state_engine(tmp_path, monkeypatch, capsys, system, K):
    monkeypatch.setattr(explicit_json, "FAST_BYTES", 0)       # read compactly, as a large file is
    monkeypatch.setattr(arrays, "ARRAY_STATES", 0)
    path = tmp_path / "system.json"
    path.write_text(dumps_explicit_system(system))
    for argv in (["--json"], []):
        assert main(["opps", str(path), "--all-states", "-K", str(K), *argv]) == 0
        streamed = capsys.readouterr().out
        assert main(["opps", str(path), "--all-states", "-K", str(K), "--engine", "reference", *argv]) == 0
        reference = capsys.readouterr().out
        if argv:
            drop = lambda doc: [{k: v for k, v in s.items() if k != "engine"} for s in doc["states"]]  # noqa: E731
            assert drop(json.loads(streamed)) == drop(json.loads(reference))
            assert {s["engine"] for s in json.loads(streamed)["states"]} <= {"vector"}
        else:
            assert "engine vector; a state a line: Des, Eq, the choice," in " ".join(streamed.split())
            assert sorted(line.split(":")[0] for line in streamed.splitlines() if ": Des " in line) == \
                sorted(system.states)
