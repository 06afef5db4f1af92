"""The type check (issue 30): mypy on the whole package with pyproject.toml's
configuration; no error in the packages that must be clean (CLEAN), and no
more errors anywhere than the checked-in baseline (.ci/mypy-baseline: the
number goes down, never up).  Exit 0 when both hold, else 1 with the errors."""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CLEAN = ("proactive_logic/model/", "proactive_logic/engines/", "proactive_logic/ltlf/", "proactive_logic/io/",
         "proactive_logic/vocabulary.py", "proactive_logic/errors.py", "proactive_logic/api.py")
BASELINE = ROOT / ".ci" / "mypy-baseline"


def errors() -> list[str]:
    from mypy import api

    out, err, _ = api.run(["--config-file", str(ROOT / "pyproject.toml"), "--no-error-summary",
                           "--cache-dir", "/dev/null", str(ROOT / "proactive_logic")])
    if err.strip():
        raise RuntimeError(err.strip())
    return [line for line in out.splitlines() if re.search(r": error: ", line)]


def problems(found: list[str]) -> list[str]:
    baseline = int(BASELINE.read_text().split()[0])
    relative = [line.replace(str(ROOT) + "/", "") for line in found]
    unclean = [line for line in relative if line.startswith(CLEAN)]
    said = [f"{len(unclean)} type errors where there must be none:"] + unclean if unclean else []
    if len(found) > baseline:
        said.append(f"{len(found)} type errors, more than the baseline's {baseline} (.ci/mypy-baseline)")
    return said


def main() -> int:
    found = errors()
    said = problems(found)
    print("\n".join(said) if said else f"types: {len(found)} errors (baseline {BASELINE.read_text().split()[0]}), "
                                        f"none in {', '.join(c.removeprefix('proactive_logic/') for c in CLEAN)}")
    return 1 if said else 0


if __name__ == "__main__":
    sys.exit(main())
