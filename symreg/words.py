"""Counted nouns in messages: "1 door", "2 doors" (every message that counts uses this)."""

from __future__ import annotations


def plural(n: int, noun: str) -> str:
    """"1 door", "2 doors"."""
    return f"{n} {noun if n == 1 else noun + 's'}"
