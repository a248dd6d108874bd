"""Plain-text renderings of solutions, runs and comparisons for the terminal (a notebook shows
the same lines and cells: symreg.outputs.notebook)."""

from __future__ import annotations

from symreg.result import Run, Solution, describe_claim
from symreg.words import plural


def format_solution(s: Solution) -> str:
    head, *details = solution_lines(s)
    return "\n".join([head] + [f"  {line}" for line in details])


def solution_lines(s: Solution) -> list[str]:
    """What a solution says, a line each: the world, method, engine and regret first."""
    head = f"world {s.world}, method {s.method} ({s.engine} engine)"
    if not s.winnable:
        return [f"{head}: no strategy guarantees the task: {s.reason}"]
    c, ev = s.certificate, s.evaluation
    if ev is None:      # an anytime solve that proved no strategy in time
        return [f"{head}: {s.reason} (least regret at least {c.lower}, "
                f"{_stopped(c.stopped)})", f"{s.seconds:.3f} s"]
    lines = [f"{head}: {_regret(s)}" if ev.winning else
             f"{head}: the strategy does not guarantee the task: {ev.failure}"]
    if ev.winning and ev.witness is None:   # a proven bound, not an evaluation
        lines.append("the strategy's regret is proven at most this; its plays were " + (
            "not valued, memory being short" if c is not None and c.stopped == "memory limit"
            else "too many to value in the time left"))
        if s.expected is not None:
            lines.append(_expected(s.expected))
    elif ev.winning:
        lines.append(f"worst-case cost {ev.worst_case_cost}, best-case cost {ev.best_case_cost}"
                     + _ties(s))
        if s.expected is not None:
            lines.append(_expected(s.expected))
        w = ev.witness
        play = (f"the robot stops in {w.path[-1]}, knowing the task impossible, after "
                f"{' '.join(w.path)} (cost {w.cost})" if w.stopped else
                f"path {' '.join(w.path)} costs {w.cost}")
        lines.append(f"regret attained {_where(w)}: {play}, the best response "
                     f"{w.best_response_cost}")
    if s.claimed_regret is not None:
        lines.append(describe_claim(s.claimed_regret))
    lines.append(f"{s.seconds:.3f} s")
    return lines


def _regret(s: Solution) -> str:
    """The regret, and with an anytime solve's certificate what is proven of it."""
    c = s.certificate
    if c is None:
        return f"regret {s.evaluation.regret}"
    if c.optimal:
        return f"regret {c.upper} (the least regret, proven)"
    return (f"regret at most {c.upper} (least regret at least {c.lower}: gap "
            f"{100 * c.gap:.1f} %, {_stopped(c.stopped)})")


def _stopped(reason: str | None) -> str:
    """Why an anytime solve stopped: within the gap, or at its time limit, test budget or
    memory limit."""
    return "stopped within the gap asked" if reason == "gap" else f"stopped at the {reason}"


def _expected(e) -> str:
    if e.value is None:
        return f"expected cost not computed: {e.reason}"
    if e.samples is not None:
        return (f"expected cost {estimate_text(e.value, e.ci95)} (estimated: the mean of "
                f"{e.samples} runs in worlds drawn with the doors' probabilities, seed "
                f"{e.seed}, and its 95 % interval)")
    return f"expected cost {e.value:.3f} (every door closed independently, with its probability)"


def estimate_text(value: float, ci95: float) -> str:
    return f"~{value:.1f} ± {ci95:.1f}"


def _ties(s: Solution) -> str:
    """Which strategy of the method's value this is (docs/design.md, "Tie-break")."""
    unbroken = s.stats.get("ties_unbroken")
    if unbroken:
        return f" (ties not broken: {unbroken})"
    if s.tie_break in (None, "none"):
        return ""
    if s.stats.get("strategy_from") == "worst-case":
        return (" (the worst-case method's strategy: the least worst-case cost of all, at the "
                "least regret)")
    return f" (least {s.tie_break} cost among the strategies attaining the value)"


def _where(w) -> str:
    """The facts the witness play sees, and how many others there are: they do not change the
    play (Fact 1), and the best response is computed with them at their best for it."""
    seen = ", ".join(f"{name} {value}" for name, value in w.revealed.items())
    other = "other " if seen else ""
    counts = ((w.unseen_doors, "door"), (w.unseen_patterns, "successor pattern"))
    unseen = [plural(n, other + noun) for n, noun in counts if n]
    if not unseen:
        return f"where {seen}" if seen else "in the only world"
    one = w.unseen_doors + w.unseen_patterns == 1
    others = (f"{' and '.join(unseen)} the play does not see, taken at "
              f"{'its' if one else 'their'} best")
    return f"where {seen} ({others})" if seen else f"with {others}"


def format_run(r: Run) -> str:
    path = " ".join(r.path)
    if r.stopped:
        return (f"environment {r.environment}: path {path}, cost {r.cost}: {r.ending}; best "
                f"response {r.best_response_cost}, regret {r.regret}")
    if not r.reached:
        return f"environment {r.environment}: path {path}: {r.ending or 'the task is not done'}"
    return (f"environment {r.environment}: path {path}, cost {r.cost}, best response "
            f"{r.best_response_cost}, regret {r.regret}")


def format_comparison(rows: list[dict], unfinished=()) -> str:
    """The table of ``compare`` from its rows' JSON, columns padded, notes below."""
    table, notes = comparison_table(rows, unfinished)
    widths = [max(len(row[i]) for row in table) for i in range(len(table[0]))]
    lines = ["| " + " | ".join(c.ljust(w) for c, w in zip(row, widths)) + " |" for row in table]
    lines.insert(1, "|" + "|".join("-" * (w + 2) for w in widths) + "|")
    return "\n".join(lines + notes)


def comparison_table(rows: list[dict], unfinished=()) -> tuple[list[list[str]], list[str]]:
    """The cells of ``compare``'s table (the header first) and the notes under it; the methods
    in ``unfinished`` were stopped by the time limit (the first while it ran, the others before
    they started)."""
    expected = any("expected_cost" in j for j in rows)   # where the doors have probabilities
    header = ["method", "regret", "worst-case", "best-case", "mean cost",
              *(["expected cost"] if expected else []), "failures", "seconds", "of which runs"]
    table = [header]
    for j in rows:
        table.append([j["method"], _regret_cell(j), _cell(j["worst_case_cost"]),
                      _cell(j["best_case_cost"]), _cell(j["mean_cost"]),
                      *([_expected_cell(j)] if expected else []),
                      failures_cell(j), f"{j['seconds']:.3f}", f"{j.get('run_seconds', 0):.3f}"])
    for i, method in enumerate(unfinished):
        table.append([method, "time limit" if i == 0 else "not run", *["-"] * (len(header) - 2)])
    notes = []
    methods, sample = sampled(rows)
    if sample:
        which = "" if len(methods) == len(rows) else f" of {', '.join(methods)}"
        notes.append(f"mean cost and failures{which}: over {sample}, not all of them")
    if expected:
        notes.append("expected cost: over every world, each door closed independently with its "
                     "probability")
    estimated = [j for j in rows if "expected_cost_ci95" in j]
    if estimated:
        notes.append(f"~E ± H: estimated, the mean of {_range(estimated)} runs in worlds drawn "
                     f"with the doors' probabilities (seed {estimated[0]['expected_cost_seed']}) "
                     "and its 95 % interval, where the strategy's plays are too many to walk")
    if any(j["regret"] is None and "regret_seen" in j for j in rows):
        notes.append(">= R (seen): its regret was not evaluated within the time limit; R is the "
                     "largest regret of its runs in the sample, so its regret is at least R")
    if any(j.get("optimal") is False for j in rows):
        notes.append("<= U (>= L): an anytime answer, its regret proven at most U and the least "
                     "regret proven at least L")
    if unfinished:
        notes.append(f"stopped by the time limit: {unfinished[0]} did not finish"
                     + (f"; {', '.join(unfinished[1:])} did not start" if unfinished[1:] else ""))
    ties: dict[str, list[str]] = {}
    for j in rows:
        if j.get("tie_break"):
            ties.setdefault(j["tie_break"], []).append(j["method"])
    if ties:
        notes.append("tie-break: " + "; ".join(f"{t} for {', '.join(m)}" for t, m in ties.items()))
    return table, notes


def _expected_cell(j: dict) -> str:
    if "expected_cost_ci95" in j:
        return estimate_text(j["expected_cost"], j["expected_cost_ci95"])
    return _cell(j.get("expected_cost"), "{:.3f}")


def _range(rows: list[dict]) -> str:
    sizes = sorted({j["expected_cost_samples"] for j in rows})
    return str(sizes[0]) if len(sizes) == 1 else f"{sizes[0]} to {sizes[-1]}"


def _regret_cell(j: dict) -> str:
    if j["regret"] is None and "regret_seen" in j:
        return f">= {j['regret_seen']} (seen)"
    if j.get("optimal") is False:
        return f"<= {_cell(j['regret'])} (>= {j['lower_bound']})"
    return _cell(j["regret"])


def format_summary(s: dict) -> str:
    """One line of ``symreg check``."""
    return (f"{s['spec']}: world {s['world']}: {plural(s['regions'], 'region')}, "
            f"{plural(s['edges'], 'edge')}, {plural(s['doors'], 'door')}, "
            f"{plural(s['patterns'], 'pattern')}; task {s['task']!r} ({s['task_class']}, "
            f"{plural(s['dfa_states'], 'DFA state')}); "
            f"{plural(s['knowledge_bits'], 'knowledge bit')}, "
            f"{plural(s['environments'], 'possible environment')}")


def sampled(rows: list[dict]) -> tuple[list[str], str]:
    """(the methods whose mean cost and failures are over a sample, "a sample of N
    environments (seed S)"), or ([], "") where every row's are over every environment."""
    rows = [j for j in rows if j.get("sample_seed") is not None]
    if not rows:
        return [], ""
    sizes = sorted({j["environments"] for j in rows})
    size = str(sizes[0]) if len(sizes) == 1 else f"{sizes[0]} to {sizes[-1]}"
    return ([j["method"] for j in rows],
            f"a sample of {size} environments (seed {rows[0]['sample_seed']})")


def count_text(n: int) -> str:
    """An exact count, shown as itself where it fits in a column: 2^82 is 4.84e+24."""
    return str(n) if n < 10**9 else f"{n:.3g}"


def failures_cell(row: dict) -> str:
    """"failures/environments"."""
    return f"{count_text(row['failures'])}/{count_text(row['environments'])}"


def _cell(x, form: str = "{}") -> str:
    return "-" if x is None else form.format(x)
