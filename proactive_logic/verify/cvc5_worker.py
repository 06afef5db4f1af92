"""cvc5 in a process of its own: a script run by
:mod:`proactive_logic.verify.cvc5_process` (it imports nothing of the package).

Input, one JSON object a line on standard input:
``{"script": <SMT-LIB text>, "timeout_ms": <int or null>}``.
Output, one JSON object a line on standard output: ``{"answers": [...]}``,
cvc5's answer to each ``check-sat`` up to the first that is not ``unsat``
(the same text cvc5 prints, e.g. ``unknown (TIMEOUT)``), or
``{"error": <one line>}`` when cvc5 cannot read or run the script.
The process ends when its input ends.
"""

from __future__ import annotations

import json
import signal
import sys


def answers(cvc5, script: str, timeout_ms: int | None) -> list[str]:
    tm = cvc5.TermManager()
    solver = cvc5.Solver(tm)
    solver.setOption("incremental", "true")
    if timeout_ms is not None:
        solver.setOption("tlimit-per", str(timeout_ms))
    symbols = cvc5.SymbolManager(tm)
    parser = cvc5.InputParser(solver, symbols)
    parser.setStringInput(cvc5.InputLanguage.SMT_LIB_2_6, script, "query")
    out: list[str] = []
    while True:
        command = parser.nextCommand()
        if command.isNull():
            return out
        text = command.invoke(solver, symbols)
        if text and text.strip():
            out.append(text.strip())
            if out[-1] != "unsat":
                return out


def main() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)  # the parent decides when this process ends
    import cvc5

    for line in sys.stdin:
        request = json.loads(line)
        try:
            reply = {"answers": answers(cvc5, request["script"], request["timeout_ms"])}
        except Exception as error:  # cvc5 refused the script: the parent reports it
            reply = {"error": " ".join(str(error).split()) or type(error).__name__}
        sys.stdout.write(json.dumps(reply) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
