"""cvc5 in a process of its own: a script run by
:mod:`proactive_logic.verify.cvc5_process` (it imports nothing of the package).

Input, one JSON object a line on standard input:
``{"script": <SMT-LIB text>, "timeout_ms": <int or null>, "options": {...}, "model": [names]}``
(``options`` and ``model`` may be left out).
Output, one JSON object a line on standard output: ``{"answers": [...]}``,
cvc5's answer to each ``check-sat`` up to the first that is not ``unsat``
(the same text cvc5 prints, e.g. ``unknown (TIMEOUT)``), or
``{"error": <one line>}`` when cvc5 cannot read or run the script.  When the
last answer is ``sat`` and ``model`` names declared functions, the reply
also has ``"model"``: the universe of every uninterpreted sort (element
names) and each named function's table over the universes of its argument
sorts (``[[arg, ..., value], ...]``; a real value as ``"p/q"`` text).
The process ends when its input ends.
"""

from __future__ import annotations

import json
import os
import signal
import sys


def answers(cvc5, script: str, timeout_ms: int | None, options: dict | None = None, model: list | None = None) -> dict:
    tm = cvc5.TermManager()
    solver = cvc5.Solver(tm)
    solver.setOption("incremental", "true")
    for name, value in (options or {}).items():
        solver.setOption(name, value)
    if timeout_ms is not None:
        solver.setOption("tlimit-per", str(timeout_ms))
    symbols = cvc5.SymbolManager(tm)
    parser = cvc5.InputParser(solver, symbols)
    parser.setStringInput(cvc5.InputLanguage.SMT_LIB_2_6, script, "query")
    out: list[str] = []
    while True:
        command = parser.nextCommand()
        if command.isNull():
            break
        text = command.invoke(solver, symbols)
        if text and text.strip():
            out.append(text.strip())
            if out[-1] != "unsat":
                break
    reply: dict = {"answers": out}
    if model and out and out[-1] == "sat":
        reply["model"] = tables(cvc5, tm, solver, symbols, model)
    return reply


def tables(cvc5, tm, solver, symbols, names: list) -> dict:
    """The universes of the uninterpreted sorts and the named functions' tables."""
    import itertools

    universes = {str(sort): solver.getModelDomainElements(sort) for sort in symbols.getDeclaredSorts()}
    functions = {str(term): term for term in symbols.getDeclaredTerms()}
    out: dict = {"universes": {sort: [str(e) for e in elements] for sort, elements in universes.items()}, "functions": {}}
    for name in names:
        f = functions.get(name)
        if f is None:
            continue
        sort = f.getSort()
        domain = sort.getFunctionDomainSorts() if sort.isFunction() else []
        if any(str(d) not in universes for d in domain):
            continue
        rows = []
        for args in itertools.product(*(universes[str(d)] for d in domain)):
            term = tm.mkTerm(cvc5.Kind.APPLY_UF, f, *args) if args else f
            value = solver.getValue(term)
            if value.isBooleanValue():
                shown = value.getBooleanValue()
            elif value.isRealValue() or value.isIntegerValue():
                shown = str(value.getRealValue())
            else:
                shown = str(value)
            rows.append([str(a) for a in args] + [shown])
        out["functions"][name] = rows
    return out


def main() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)  # the parent decides when this process ends
    replies = os.fdopen(os.dup(1), "w")  # the replies' own channel: whatever cvc5 prints goes to stderr
    os.dup2(2, 1)
    import cvc5

    for line in sys.stdin:
        request = json.loads(line)
        try:
            reply = answers(cvc5, request["script"], request["timeout_ms"], request.get("options"), request.get("model"))
        except Exception as error:  # cvc5 refused the script: the parent reports it
            reply = {"error": " ".join(str(error).split()) or type(error).__name__}
        replies.write(json.dumps(reply) + "\n")
        replies.flush()


if __name__ == "__main__":
    main()
