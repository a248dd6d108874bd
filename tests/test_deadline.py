"""--timeout: the command runs in a child the parent kills when the alarm cannot interrupt it
(a BDD operation in C); what the child reported before is kept (issue 13, item 13)."""

from __future__ import annotations

import json
import signal
import subprocess
import sys

from symreg import deadline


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
