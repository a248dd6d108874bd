"""--timeout: the command runs in a child the parent kills when the alarm cannot interrupt it
(a BDD operation in C); what the child reported before is kept."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from lark.exceptions import VisitError

from symreg.runtime import deadline

from symreg.language import parser
from symreg.errors import ResourceLimit


def test_a_child_deaf_to_the_alarm_is_killed_and_its_reports_kept(capsys):
    kept = []

    def deaf() -> int:
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM})  # as inside a C call
        deadline.report({"method": "exact"})
        while True:
            pass

    assert deadline.run(deaf, 0.1, kept.extend) == 2
    assert kept == [{"method": "exact"}]
    assert capsys.readouterr().err == "the time limit of 0.1 s was reached\n"


def test_the_childs_exit_code_and_a_finished_child_is_not_killed():
    def slow_output() -> int:
        deadline.finished()
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM})
        for _ in range(3_000_000):   # longer than the limit, after the result exists
            pass
        return 1

    assert deadline.run(lambda: 1, 30, lambda _: None) == 1
    assert deadline.run(slow_output, 0.01, lambda _: None) == 1


def test_compare_at_its_time_limit_prints_a_marked_table(tmp_path):
    spec = tmp_path / "city.srg"
    subprocess.run([sys.executable, "-m", "symreg", "generate", "city", "--size", "12",
                    "--doors", "40", "-o", spec], check=True)
    out = subprocess.run([sys.executable, "-m", "symreg", "compare", spec, "--timeout", "0.01",
                          "--methods", "exact,paper", "--json"], capture_output=True, text=True)
    assert out.returncode == 2 and out.stderr == "the time limit of 0.01 s was reached\n"
    assert json.loads(out.stdout) == [{"method": "exact", "finished": False},
                                      {"method": "paper", "finished": False}]


def test_a_bug_in_the_child_shows_its_traceback_and_exits_3(capsys):
    def broken() -> int:
        raise ZeroDivisionError("a bug")

    assert deadline.run(broken, 30, lambda _: None) == 3   # an internal error, not "no strategy"
    err = capsys.readouterr().err
    assert err.startswith("Traceback") and "ZeroDivisionError: a bug" in err


def test_a_limit_raised_where_python_ignores_it_comes_again():
    """An alarm that goes off in a garbage collector's callback is printed and dropped by
    Python ("Exception ignored"): the budget goes off again until its block is left (a compare
    row once ran past its time limit so), and not after."""
    with pytest.raises(deadline.OverBudget):
        with deadline.budget(0.01):
            try:
                time.sleep(1)
            except deadline.OverBudget:
                pass            # as Python does with an exception raised in a gc callback
            time.sleep(1)
    time.sleep(2 * deadline.AGAIN)      # the timer is off once the block is left
    assert signal.getitimer(signal.ITIMER_REAL)[0] == 0


def test_the_alarm_waits_until_an_import_is_over(tmp_path, monkeypatch):
    """The alarm goes off while the module still runs its body; the module must be whole
    when the limit comes out (a half-made module would have left ``sys.modules``)."""
    (tmp_path / "slow_module.py").write_text(
        "import time\nstart = time.monotonic()\nwhile time.monotonic() - start < 0.2:\n"
        "    pass\ncomplete = True\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "slow_module", raising=False)
    with pytest.raises(ResourceLimit, match="the limit"):
        with deadline.alarm(0.02, "the limit"):
            import slow_module  # noqa: F401
            while True:
                pass
    assert sys.modules["slow_module"].complete
    del sys.modules["slow_module"]


def test_the_alarm_comes_out_of_lark_as_the_limit(monkeypatch):
    """Lark builds its grammar with transformers that call transformers: an alarm in there
    reaches the parser wrapped twice, and must come out as the limit, not as lark's error."""
    def building():
        raise VisitError("expansion", None, VisitError("expansions", None, ResourceLimit("limit")))

    monkeypatch.setattr(parser, "_parser", building)
    with pytest.raises(ResourceLimit, match="limit"):
        parser.parse("region a\n")


def test_the_timeout_covers_encoding_the_strategy_file(cli, tmp_path, monkeypatch):
    """Encoding a strategy file may take as long as the solve: it runs within --timeout, and
    a timeout there leaves no file (only writing and printing come after)."""
    import time

    import symreg.cli.solve
    real = symreg.cli.solve.dumps
    monkeypatch.setattr(symreg.cli.solve, "dumps",
                        lambda *a: time.sleep(5) or real(*a))
    out = tmp_path / "s.json"
    spec = Path(__file__).resolve().parents[1] / "specs" / "motivating.srg"
    run = cli("solve", spec, "--timeout", "1.5", "-o", out, "--quiet")
    assert run.code == 2 and "time limit" in run.err and not out.exists()
