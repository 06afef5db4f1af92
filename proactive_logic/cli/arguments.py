"""``proactive``'s argument parser: one sub-parser per command."""

from __future__ import annotations

import argparse
from fractions import Fraction

from .. import __version__
from ..model.conventions import MAX_LENGTH
from ..vocabulary import CHECKER_DOES, AspEncoding, Checker, described, EngineName, Mode, PictureFormat, PolicyName, RecognitionMethod, words
from .options import (
    EXIT_CODES_HELP, Parser, bounded, conventions_option, engine_and_json, engine_options, json_option, lookahead_option,
    planner_options, positive_at_most, rational, scenario_argument, seconds, set_option, solver_timeout_option, start_option,
    subcommand, system_argument, cluster_options, command,
)
from ..limits import MAX_PICTURE_STATES, DEFAULT_DEADLINE, MAX_CHECKS_LIMIT, MAX_EXPORT_LIMIT, MAX_PROVE_LOOKAHEAD, MAX_PROVE_STATES

bounded_states = positive_at_most(MAX_PROVE_STATES, "a query grows as the states squared times K")


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="proactive",
        description="Proactive robots by human intention recognition and equilibrium maintenance, computed exactly.",
        epilog=EXIT_CODES_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"proactive-logic {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for add in (_opps, _run, _explain, _recognize, _reproduce, _crosscheck, _check, _graph, _export_facts, _prove,
                _export, _scenarios, _sweep, _synthesize, _simulate, _serve):
        add(sub)
    return parser


def _opps(sub) -> None:
    p = subcommand(sub, "opps", "opportunities, Eq and EqM's choice at a state",
                   "Every inferred opportunity Opp_i(a, s, k) > 0, Eq(s, K) and the chosen one.")
    p.add_argument("system", metavar="SYSTEM", help="explicit-system JSON file, scenario directory or built-in scenario name")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--state", metavar="S", help="the state to evaluate (a name, an unnamed state's "
                                                    "u and 8 digits, or {atoms}; default: the initial state)")
    which.add_argument("--all-states", action="store_true", help="every state (a scenario's named states)")
    lookahead_option(p)
    engine_and_json(p, "which engine computes (default: reference; with --all-states on an explicit file of "
                       "10,000 states or more, vector: every state at once by arrays, the answer streamed)")
    p.set_defaults(func=command("systems", "cmd_opps"), engine=None)


def _run(sub) -> None:
    p = subcommand(sub, "run", "the pipeline at each state of an observed run (the paper's tables)",
                   "For each labelled state of an observed run: the opportunities inferred and the activity chosen.")
    scenario_argument(p)
    p.add_argument("--mode", choices=tuple(Mode), help="which proactive system to run (default: the paper's three, hirr, eqm and integrated; early is early integration, docs/early-integration.md)")
    p.add_argument("--run", metavar="LABEL", help="which observed run (default: the mode's run, else the first)")
    lookahead_option(p)
    set_option(p)
    engine_and_json(p)
    planner_options(p)
    p.set_defaults(func=command("commands", "cmd_run"))


def _recognize(sub) -> None:
    p = subcommand(sub, "recognize", "human intention recognition on any STRIPS-style PDDL domain",
                   "The shortest plan to each goal (Fast Downward, optimal), the intention and the next action.")
    p.add_argument("--domain", required=True, metavar="D.pddl")
    p.add_argument("--problem", required=True, metavar="P.pddl", help="its initial state is used; its :goal is ignored")
    p.add_argument("--goals", required=True, metavar="GOALS", help="one goal per line, e.g. (and (taken bread) (taken butter))")
    p.add_argument("--observations", metavar="OBS",
                   help="ground actions, one per line: applied in order from the initial state (shortest-plan), "
                        "or an ordered subsequence of the plan with gaps (cost-difference)")
    p.add_argument("--method", choices=tuple(RecognitionMethod), default=RecognitionMethod.SHORTEST_PLAN,
                   help="shortest-plan (default, the paper's: the unique cheapest remaining plan from the observed "
                        "state; not meant for observations with gaps), cost-difference (Ramirez and Geffner 2010: a "
                        "posterior from c(G, O) - c(G, not O), exact or bounded within --deadline), landmark or "
                        "landmark-uniqueness (Pereira, Oren and Meneguzzi 2017: landmark goal completion, "
                        "uniqueness), relaxed-plan (after Ramirez and Geffner 2009: observations in a relaxed plan)")
    p.add_argument("--deadline", type=seconds, default=DEFAULT_DEADLINE, metavar="SECONDS",
                   help=f"the whole recognition's time (default {DEFAULT_DEADLINE:g}); cost-difference answers "
                        "with bounds for the costs its searches did not finish by then")
    p.add_argument("--threshold", type=rational, default=Fraction(0), metavar="T",
                   help="with landmark, landmark-uniqueness, relaxed-plan: most likely = every goal scoring at least "
                        "the best score minus T (default 0, in [0, 1])")
    p.add_argument("--beta", type=rational, default=Fraction(1), metavar="B",
                   help="with cost-difference: P(O|G) = 1 / (1 + exp(B * delta)) (default 1, must be > 0)")
    p.add_argument("--priors", metavar="FILE", help="with cost-difference: '<probability> <goal>' per line (default: uniform)")
    json_option(p)
    planner_options(p)
    p.set_defaults(func=command("commands", "cmd_recognize"))


def _reproduce(sub) -> None:
    p = subcommand(sub, "reproduce", "the paper's Tables 2, 3 and 4 beside the computed ones",
                   "Every cell of the paper's tables (paper_tables.toml in the scenario) beside the computed value.")
    scenario_argument(p)
    engine_and_json(p)
    planner_options(p)
    p.set_defaults(func=command("commands", "cmd_reproduce"))


def _crosscheck(sub) -> None:
    p = subcommand(sub, "crosscheck", "every EqM value by every engine, compared",
                   "Every Opp_i(a, s, k), Eq(s, K) and the chosen opportunity at every state, by each engine; "
                   "exit 1 on any mismatch.")
    p.add_argument("system", metavar="SYSTEM_OR_SCENARIO", help="explicit-system JSON file, scenario directory or built-in scenario name")
    p.add_argument("--engines", metavar="LIST",
                   help=f"comma-separated, first is the baseline (default: reference,asp,smt; scenarios also "
                        f"asp-factored); from {words(EngineName)}")
    p.add_argument("--mode", choices=(Mode.EQM, Mode.EARLY), default=Mode.EQM,
                   help="eqm (default): the system itself; early: at each state, the intention-aware system of "
                        "early integration (docs/early-integration.md; HIRR plans at each state)")
    lookahead_option(p)
    conventions_option(p)
    solver_timeout_option(p)
    planner_options(p)
    json_option(p)
    p.set_defaults(func=command("commands", "cmd_crosscheck"))


def _check(sub) -> None:
    p = subcommand(sub, "check", "LTLf properties of the closed loop, checked on every trace, with counterexamples",
                   "Whether a property holds on every trace of the closed loop (policy, free-run, the human ignoring "
                   "messages) from the start state, up to the length H; a violation comes with a counterexample "
                   "trace, replayed by the reference simulator. The language and the loop: docs/properties.md.")
    system_argument(p)
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument("--property", metavar="FORMULA", help="an LTLf formula, e.g. 'G (outside(user) -> warned(user))'")
    what.add_argument("--query", metavar="QUERY",
                      help="a quantitative query, answered exactly: 'P=? [ F hail ]', 'P>=0.99 [ G !hail ]', "
                           "'R{did(remind)}=? [ C ]' (docs/probabilities.md); exit 1 when a bounded one fails")
    what.add_argument("--all", action="store_true",
                      help="every property of the properties file, each against its expected outcomes; exit 1 if one differs")
    p.add_argument("--policy", choices=tuple(PolicyName),
                   help=f"whose closed loop: {words(PolicyName)}; required with --property (with --all: only the "
                        f"expectations of this policy)")
    p.add_argument("--properties", metavar="FILE", help="with --all: the file (default: SCENARIO/properties.toml)")
    p.add_argument("--vary", metavar="NAME",
                   help="with --query: the answer as an exact function of the probability NAME (ignore.warn, "
                        "RULE.p) and, for a bounded query, where it holds (docs/probabilities.md)")
    p.add_argument("-H", "--length", "--horizon", dest="length", type=bounded(MAX_LENGTH), metavar="H",
                   help="only traces of at most H steps, each read as a finite trace (a bounded answer: 'holds for "
                        "traces of at most H steps'); default: every maximal trace, to the end of the free-run or, "
                        "where the loop has cycles, forever (LTL on infinite traces; docs/properties.md); "
                        "--horizon is the old spelling")
    lookahead_option(p, help="EqM's look-ahead K (default: the scenario's)", old_spelling=False)
    start_option(p)
    set_option(p)
    p.add_argument("--checker", choices=tuple(Checker),
                   help="default: asp with -H or on an acyclic loop, explicit on a loop with cycles. "
                        + described(CHECKER_DOES))
    p.add_argument("--trace-out", metavar="FILE", help="write the counterexample as JSON (proactive-logic/trace@2: a finite trace or a lasso)")
    p.add_argument("--facts-out", metavar="FILE",
                   help="write the loop and the formula as facts for encodings/asp/loop.lp, "
                        "to run with clingo alone (see encodings/README.md)")
    engine_options(p, "which engine computes EqM's choices (default: vector, the reference engine's definitions "
                      "per state for all actions; the replay always uses reference)", show_encoding=False,
                   default=EngineName.VECTOR)
    conventions_option(p)
    solver_timeout_option(p)
    json_option(p)
    planner_options(p)
    p.set_defaults(func=command("check", "cmd_check"))


def _graph(sub) -> None:
    p = subcommand(sub, "graph", "draw the state graph (the paper's Figure 3), with a run or a trace over it",
                   "States as nodes (name, distinguishing atoms, Des on one red-to-green scale), free-run transitions "
                   "as arrows, laid out by time step; optionally an observed run (--run) or a counterexample trace of "
                   "proactive check (--trace) drawn over it, with the robot's actions on the edges.")
    system_argument(p)
    p.add_argument("-o", "--output", required=True, metavar="FILE", help="FILE.svg, FILE.png or FILE.dot")
    p.add_argument("--format", choices=tuple(PictureFormat), help="default: from the file name")
    p.add_argument("--run", metavar="LABEL", help="draw this observed run over the free-run")
    p.add_argument("--trace", metavar="FILE", help="draw this trace (proactive check --trace-out) over the free-run")
    p.add_argument("--around", metavar="S", help="draw the free-run around the state S (with --depth: N steps of it)")
    p.add_argument("--depth", type=positive_at_most(MAX_LENGTH), metavar="N",
                   help="follow the free-run at most N steps from the start (or from --around)")
    p.add_argument("--only-trace", action="store_true",
                   help="with --run or --trace: draw only the states of the run or trace, not the free-run around them")
    p.add_argument("--max-drawn", type=positive_at_most(MAX_PICTURE_STATES), default=None, metavar="N",
                   help="past N states (default 40) draw those nearest the start and the run, and say how many "
                        "were left out")
    start_option(p)
    lookahead_option(p)
    engine_options(p, argparse.SUPPRESS, show_encoding=False)
    planner_options(p)
    p.set_defaults(func=command("commands", "cmd_graph"))


def _export_facts(sub) -> None:
    p = subcommand(sub, "export-facts", "write ASP facts for the plain clingo executable (see encodings/README.md)",
                   "Write the system as facts for encodings/asp/eqm.lp (explicit) or factored.lp + eqm.lp (factored).")
    p.add_argument("system", metavar="SYSTEM", help="explicit-system JSON file, scenario directory or built-in scenario name")
    p.add_argument("-o", "--output", required=True, metavar="FILE", help="output file ('-' for standard output)")
    p.add_argument("--encoding", choices=tuple(AspEncoding), default=AspEncoding.EXPLICIT,
                   help="explicit (default): every state listed, for eqm.lp; factored: the scenario's rules, "
                        "for factored.lp + eqm.lp, one state (--state)")
    p.add_argument("--state", metavar="S", help="the state to evaluate (default: all; required for factored)")
    lookahead_option(p)
    p.set_defaults(func=command("commands", "cmd_export_facts"))


def _prove(sub) -> None:
    p = subcommand(sub, "prove", "the theorem catalogue, proved by z3 and cvc5 or refuted with a counterexample",
                   "Every theorem of the catalogue (proactive_logic/verify/catalogue.py) for every system up to the "
                   "bound; exit 0 only when every outcome is the expected one.")
    p.add_argument("--theorem", metavar="NAME", help="one theorem (default: all)")
    p.add_argument("--list", action="store_true", help="list the theorems and stop")
    p.add_argument("--scope", choices=["unbounded", "bounded", "all"], default="all",
                   help="unbounded: for every finite system and every K (uninterpreted sorts, induction on K); "
                        "bounded: for every system up to --bound states and K up to -K; all (default): both, "
                        "the unbounded set first")
    p.add_argument("--recheck", metavar="DIR",
                   help="re-run z3 and cvc5 on the queries stored in DIR (e.g. proofs/unbounded) and compare "
                        "their answers with the stored ones, without the catalogue")
    p.add_argument("--bound", type=bounded_states, default=4, metavar="N",
                   help=f"systems of up to N states (default: 4, at most {MAX_PROVE_STATES}; the unbounded scope "
                        f"covers every size)")
    lookahead_option(p, default=3, maximum=MAX_PROVE_LOOKAHEAD,
                     help=f"look-aheads up to K (default: 3, at most {MAX_PROVE_LOOKAHEAD}: a query grows with K "
                          f"and N; --horizon is the old spelling)")
    p.add_argument("--output-dir", metavar="DIR",
                   help="where counterexamples (.json), unknown queries (.smt2) and the unbounded "
                        "proofs' queries and answers (unbounded/) go (default: a new temporary directory, "
                        "named in the answer)")
    p.add_argument("--sweep", action="store_true",
                   help="prove the bounded theorems as cells on Dask, one per theorem, with the same outcomes "
                        "(--workers or --scheduler imply it; docs/sweep.md)")

    cluster_options(p)
    solver_timeout_option(p)
    json_option(p)
    p.set_defaults(func=command("commands", "cmd_prove"))


def _export(sub) -> None:
    from ..model.slice import MAX_EXPORT_STATES

    p = subcommand(sub, "export", "write a scenario's system, or the slice EqM needs at some states, as explicit-system JSON",
                   "Write every state reachable from the scenario's initial and named states, by the free-run and "
                   "every robot action, each with its successors and its actions' results, as explicit-system JSON: "
                   "every question asked of the file has the scenario's answer. With --slice, only what EqM needs at "
                   "the named states (or at --state) with look-ahead K, marked as a slice: a question about a state "
                   "whose answer needs what the slice left out is refused. docs/scenario-format.md")
    p.add_argument("scenario", metavar="SCENARIO", help="scenario directory or built-in scenario name (with --loop "
                                                        "also an explicit-system JSON file)")
    p.add_argument("-o", "--output", required=True, metavar="FILE", help="output file ('-' for standard output)")
    lookahead_option(p, help="EqM's look-ahead K, written in the file; with --slice the K the slice is made for; "
                             "with --loop the policy's (default: the scenario's)")
    p.add_argument("--slice", action="store_true",
                   help="write only the part EqM needs at the named states (or at --state) with look-ahead K")
    p.add_argument("--state", action="append", metavar="S",
                   help="with --slice: a state to slice at, by name (an unnamed state's u and 8 digits as every "
                        "table prints it, or {atoms}); repeatable (default: every named state)")
    p.add_argument("--loop", choices=tuple(PolicyName), metavar="POLICY",
                   help=f"write the closed loop of this policy ({words(PolicyName)}) from --state instead, as an MDP "
                        f"for PRISM or Storm (--format prism or drn; atoms and did(...) as labels): every branch a "
                        f"choice, the end of the free-run a sink 'end'; with -H to H steps (docs/properties.md)")
    p.add_argument("--format", choices=("json", "prism", "drn"), default="json",
                   help="json (default): the explicit-system format; prism, drn: the closed loop (--loop)")
    p.add_argument("-H", "--length", dest="length", type=bounded(MAX_LENGTH), metavar="H",
                   help="with --loop: the loop to H steps (default: every state it reaches, cycles and all)")
    p.add_argument("--max-states", type=positive_at_most(MAX_EXPORT_LIMIT, "about 10 KB of memory a state"), metavar="N",
                   help=f"refuse a whole system of more than N states (default: {MAX_EXPORT_STATES:,})")
    p.set_defaults(func=command("systems", "cmd_export"))


def _explain(sub) -> None:
    p = subcommand(sub, "explain", "why this choice: each degree's derivation and its witnesses",
                   "The chosen opportunity at a state and the runner-up (the best opportunity of another action), "
                   "each degree derived: the formula of its type, the future state that attains each min and max "
                   "and the Des rules that give it its Des; for HIRR the plan and the Des change.")
    system_argument(p)
    start_option(p)
    p.add_argument("--mode", choices=tuple(Mode), help="the proactive system (default: integrated for a scenario, eqm "
                                                  "for an explicit system)")
    p.add_argument("--full", action="store_true",
                   help="show every state by its atoms (default: a state without a name by what differs from the "
                        "state explained, s{+burning, -stove_on})")
    p.add_argument("--sensitivity", action="store_true",
                   help="also, for each Des rule that can matter, the effect e and K: the exact interval of values "
                        "in which the decision stays, and the decision beyond each end (scenarios)")
    lookahead_option(p)
    set_option(p)
    conventions_option(p)
    planner_options(p)
    json_option(p)
    p.set_defaults(func=command("commands", "cmd_explain"))


def _synthesize(sub) -> None:

    p = subcommand(sub, "synthesize", "values of Des rules (and e) for which a property holds on every trace",
                   "Counterexample-guided: z3 proposes values in the ranges, the closed loop is checked with them, "
                   "and the region of values with the same choices is kept (the property holds) or cut (its "
                   "counterexample stays one); until every value is decided. Gives a witness, re-checked by "
                   "proactive check, and the holding region as exact boxes (or as cells, when a boundary compares "
                   "two varied values), or proves that no value in the ranges works. docs/sensitivity.md.")
    scenario_argument(p)
    p.add_argument("--property", required=True, metavar="FORMULA", help="the LTLf property (docs/properties.md)")
    p.add_argument("--policy", required=True, choices=tuple(PolicyName), help="whose closed loop")
    p.add_argument("--vary", required=True, action="append", metavar="RULE[,RULE...]",
                   help="the Des rules to vary, by name (e: HIRR's effect); repeatable")
    p.add_argument("--range", action="append", default=[], metavar="RULE=LO..HI",
                   help="the values a varied rule may take, exact (default: 0..1)")
    p.add_argument("-H", "--length", dest="length", type=bounded(MAX_LENGTH), metavar="H",
                   help="traces of at most H steps (default: to the end of the free-run)")
    lookahead_option(p, help="EqM's look-ahead K (default: the scenario's)", old_spelling=False)
    start_option(p)
    p.add_argument("--checker", choices=tuple(Checker),
                   help="default: as check's; the witness is re-checked with asp, or with explicit when asp ran. "
                        + described(CHECKER_DOES))
    p.add_argument("--max-checks", type=positive_at_most(MAX_CHECKS_LIMIT), default=200, metavar="N",
                   help="at most N closed-loop checks (default: 200); an answer cut short says so")
    conventions_option(p)
    solver_timeout_option(p)
    planner_options(p)
    json_option(p)
    p.set_defaults(func=command("synthesize", "cmd_synthesize"))


def _scenarios(sub) -> None:
    p = subcommand(sub, "scenarios", "the built-in examples, which every command takes by name",
                   "The scenarios and PDDL examples shipped with proactive-logic. Wherever a command takes a "
                   "scenario, a system or a file, a built-in example's name works too (hiking, "
                   "breakfast/domain.pddl) unless a file or directory of that name exists here.")
    json_option(p)
    p.set_defaults(func=command("commands", "cmd_scenarios"))


def _sweep(sub) -> None:

    p = subcommand(sub, "sweep", "run or check for every cell of a parameter grid, on Dask, with a heat-map",
                   "For every combination of the --grid values (Des rules by name, HIRR's effect e, the look-ahead "
                   "K, probabilities): the choice of the policy's mode at each state of the scenario's observed run, "
                   "with --property the verdict on the closed loop, or with --query its exact value. Cells run where the work "
                   "is best run: in this process, a process pool or Dask (an embedded LocalCluster, or --scheduler; "
                   "--executor); the table does not depend on the workers. docs/sweep.md")
    scenario_argument(p)
    p.add_argument("--grid", action="append", required=True, metavar="SPEC",
                   help="NAME=LO..HI:N (N steps), K=LO..HI or NAME=V1,V2,...; repeat for more axes "
                        "(NAME: a Des rule, e, K, or a probability: ignore.NAME, RULE.p)")
    p.add_argument("--policy", choices=tuple(PolicyName),
                   help="whose choices or loop (default: integrated when the scenario has goals, else eqm)")
    what = p.add_mutually_exclusive_group()
    what.add_argument("--property", metavar="FORMULA", help="check this LTLf formula in every cell (as proactive check)")
    what.add_argument("--query", metavar="QUERY", help="answer this quantitative query in every cell, exactly (as "
                                                       "check --query; docs/probabilities.md)")
    p.add_argument("--run", metavar="LABEL", help="without --property: which observed run (default: the mode's, else the first)")
    p.add_argument("-H", "--length", dest="length", type=bounded(MAX_LENGTH), metavar="H",
                   help="with --property: traces of at most H steps (default: to the end of the free-run)")
    p.add_argument("--state", metavar="S", help="with --property the start state (default: the initial one); "
                                                "else the one state whose choice is swept")
    p.add_argument("--checker", choices=tuple(Checker),
                   help="with --property (default: as check's). " + described(CHECKER_DOES))
    cluster_options(p, executor=True)
    p.add_argument("-o", "--output", metavar="FILE", help="write the table as FILE.csv or FILE.json "
                                                         "(default: print a text table)")
    p.add_argument("--picture", metavar="FILE", help="draw the heat-map as FILE.svg or FILE.png (one or two parameters)")
    solver_timeout_option(p)
    planner_options(p)
    json_option(p)
    p.set_defaults(func=command("sweep", "cmd_sweep"))


def _simulate(sub) -> None:
    p = subcommand(sub, "simulate", "the decision loop online against a simulated home, a line per tick",
                   "The robot's online loop (proactive_logic.runtime) ticking against the scenario's own model: at "
                   "each tick the state observed, what changed, the intention, the decision and the verdict of "
                   "each watched property (true, false, presumably true, presumably false); the world's choices "
                   "drawn with --seed, by the scenario's probabilities where it gives them. docs/robot.md")
    system_argument(p)
    p.add_argument("--steps", type=positive_at_most(MAX_LENGTH), default=20, metavar="N",
                   help="at most N ticks (default 20; the run also ends where the free-run ends)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="the seed of the world's draws (default 0)")
    p.add_argument("--policy", choices=tuple(PolicyName), default=PolicyName.INTEGRATED,
                   help=f"the robot's policy ({words(PolicyName)}; default integrated)")
    p.add_argument("--property", action="append", metavar="FORMULA",
                   help="watch this property (repeatable; default: the formulas of the scenario's properties.toml)")
    p.add_argument("--script", metavar="FILE", help="follow this trace (check --trace-out) instead of drawing")
    p.add_argument("--trace-out", metavar="FILE", help="write the run as a trace (proactive-logic/trace@2)")
    lookahead_option(p, help="EqM's look-ahead K (default: the scenario's)", old_spelling=False)
    start_option(p)
    json_option(p)
    planner_options(p)
    p.set_defaults(func=command("simulate", "cmd_simulate"))


def _serve(sub) -> None:
    p = subcommand(sub, "serve", "the decision loop as a local HTTP + JSON service, with WebSocket events",
                   "One decision loop per session (a scenario, a policy, the properties to watch): POST what the "
                   "robot observes, get the decision; POST whether it took effect; WebSocket events for decisions "
                   "and verdicts. Every change is written to SQLite (WAL) before it is answered, so a service "
                   "killed and started again on the same --db resumes each session. docs/robot.md")
    p.add_argument("--host", default="127.0.0.1", help="the address to listen on (default 127.0.0.1: this machine)")
    p.add_argument("--port", type=positive_at_most(65535), default=8765, metavar="N", help="the port (default 8765)")
    p.add_argument("--db", default="proactive-serve.sqlite", metavar="FILE",
                   help="the sessions' history (SQLite; default proactive-serve.sqlite here)")
    p.set_defaults(func=command("serve", "cmd_serve"))
