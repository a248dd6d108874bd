"""Shared fixtures: run `symreg check` on .srg text written to a temporary file."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest

from symreg.cli import main


@dataclass
class Run:
    code: int
    out: str
    err: str


@pytest.fixture
def srg_file(tmp_path):
    """Write .srg text (str) or bytes to a file in tmp_path; returns its path."""
    def write(content: str | bytes, name: str = "spec.srg") -> Path:
        path = tmp_path / name
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")
        return path
    return write


@pytest.fixture
def cli(capsys):
    """Call ``symreg.cli.main(argv)`` and return its exit code and captured output."""
    def run(*argv) -> Run:
        capsys.readouterr()
        code = main([str(a) for a in argv])
        captured = capsys.readouterr()
        return Run(code, captured.out, captured.err)
    return run
