"""Turn ``proactive prove --json`` (standard input) into the record
``proofs/outcomes.json`` (standard output): theorem -> scope, z3, cvc5, outcome."""

import json
import sys


def record(report: dict) -> dict:
    return {"bound": report["bound"], "lookahead": report["lookahead"],
            "theorems": {t["theorem"]: {"scope": t["scope_text"], **{k: t[k] for k in ("z3", "cvc5", "outcome")}}
                         for t in report["theorems"] if t["scope"]["kind"] == "bounded"}}


if __name__ == "__main__":
    json.dump(record(json.load(sys.stdin)), sys.stdout, indent=2)
    sys.stdout.write("\n")
