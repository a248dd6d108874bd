"""Writing a ``World`` back as ``.srg`` text (docs/language.md): ``parser.parse(to_srg(w)).world == w``.

It exists so that worlds built in Python (random worlds in property tests, generated maps) can be
written to files that every command reads, and so that the parser can be tested by round trips.
The text is canonical rather than pretty: one region per line, every passage one-way in
``world.edges`` order, every environment with each fact explicit.
"""

from __future__ import annotations

import re

from symreg.model import DOOR_VALUES, World

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def to_srg(world: World) -> str:
    """The ``.srg`` text of ``world``.

    The round trip gives back an equal World when ``world.doors`` lists each door in the order
    of its first edge, as the parser builds it; otherwise the text means the same world with the
    doors reordered. Raises ValueError for what the language cannot say: a name that is not an
    identifier, a door gating no edge, a task containing a quote or a line break.
    """
    for name in _names(world):
        if not _NAME.match(name):
            raise ValueError(f"{name!r} is not a .srg name (an identifier)")
    if '"' in world.task or "\n" in world.task:
        raise ValueError(f"the task {world.task!r} cannot be quoted in .srg")
    lines = [f"world {world.name}"]
    for r in world.regions:
        line = f"region {r.name}"
        if r.labels:
            line += " : " + ", ".join(sorted(r.labels))
        if r.at is not None:
            line += f" at ({r.at[0]!r}, {r.at[1]!r})"
        lines.append(line)
    lines.append(f"start {world.start}")

    doors = {d.name: d for d in world.doors}
    printed: set[str] = set()
    for e in world.edges:
        if e.door is None:
            lines.append(f"edge {e.source} -> {e.target} cost {e.cost}")
            continue
        line = f"door {e.door} : {e.source} -> {e.target} cost {e.cost}"
        door = doors.get(e.door)
        if e.door not in printed and door is not None and door.p_closed is not None:
            line += f" closed with probability {door.p_closed!r}"
        if e.door not in printed and door is not None and door.seen_at:
            line += " seen at " + ", ".join(sorted(door.seen_at))
        printed.add(e.door)
        lines.append(line)
    unused = [d.name for d in world.doors if d.name not in printed]
    if unused:
        raise ValueError(f"door {unused[0]!r} gates no edge, so .srg cannot declare it")

    for p in world.patterns:
        options = " | ".join("{" + ", ".join(sorted(o)) + "}" for o in p.options)
        lines.append(f"successors {p.region} : {options}")
    lines.append(f'task "{world.task}"' + (" where possible" if world.where_possible else ""))

    for env in world.environments:
        values = []
        for fact, v in zip(world.facts, env.values):
            values.append(f"{fact.name} {DOOR_VALUES[v]}" if fact.kind == "door"
                          else f"{fact.name} = {v + 1}")
        lines.append(f"environment {env.name} {{ {', '.join(values)} }}")
    return "\n".join(lines) + "\n"


def as_name(text: str, prefix: str) -> str:
    """``text`` as a .srg name (for worlds named after their files): every character that
    cannot be in a name becomes ``_``, and ``prefix`` goes first where it would not start one."""
    name = re.sub(r"[^A-Za-z0-9_]", "_", text)
    return name if _NAME.match(name) else prefix + name


def _names(world: World):
    yield world.name
    for r in world.regions:
        yield r.name
        yield from r.labels
    for d in world.doors:
        yield d.name
    for env in world.environments:
        yield env.name
