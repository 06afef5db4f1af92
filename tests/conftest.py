import os
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

sys.path.insert(0, str(Path(__file__).parent))

settings.register_profile("ci", max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", max_examples=60, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

ROOT = Path(__file__).resolve().parent.parent
HIKING = ROOT / "examples" / "hiking"


@pytest.fixture(scope="session")
def hiking():
    from proactive_logic.scenario.loading import load

    return load(HIKING)


@pytest.fixture(scope="session")
def hiking_pipeline(hiking):
    from proactive_logic.pipeline.decision import Pipeline

    return Pipeline(hiking.scenario, hiking.system)
