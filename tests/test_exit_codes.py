"""Exit codes as documented: 0 done, 1 no strategy guarantees the task, 2 an error (bad input,
a limit), 3 an internal error -- a bug is never reported as "no strategy"."""

from __future__ import annotations

from pathlib import Path

import symreg.api

MOTIVATING = Path(__file__).resolve().parents[1] / "specs" / "motivating.srg"


def test_a_bug_exits_3_with_a_sentence_and_the_traceback(cli, monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("a deliberate fault")
    monkeypatch.setattr(symreg.api, "solve", broken)
    monkeypatch.setattr("symreg.cli.solve.solve", broken)
    out = cli("solve", MOTIVATING)
    assert out.code == 3
    assert "internal error" in out.err and "a deliberate fault" in out.err
    assert "Traceback" in out.err


def test_done_unwinnable_and_bad_input(cli, srg_file):
    assert cli("solve", MOTIVATING).code == 0
    trapped = srg_file('region a\nregion b : goal\nstart a\ndoor d : a -> b cost 1\n'
                       'task "F goal"\n')
    assert cli("solve", trapped).code == 1
    bad = cli("solve", srg_file("region a\nstart b\n"))
    assert bad.code == 2 and "Traceback" not in bad.err
