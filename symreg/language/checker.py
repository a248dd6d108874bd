"""Statement records to a checked ``Spec``: names resolved, the world's rules checked, the
``World`` built once when every check has passed.

Every error is a ``SpecError`` at file:line:column; an undeclared name gets the nearest declared
one as a suggestion; a task proposition that labels no region is an error too (a typo, or a
label forgotten, would silently make the task another one). The checks run in a fixed order
(declarations, passages, doors, patterns, task, environments), so a file with several errors
always reports the same one.
"""

from __future__ import annotations

import difflib
import math
from typing import TYPE_CHECKING

from symreg.automaton import TaskAutomaton, TaskError, translate
from symreg.errors import SpecError
from symreg.language.facts import MAX_DIGITS, DoorValue, PatternNumber, PatternSet, Values
from symreg.model import (Door, Edge, Environment, Fact, Pattern, Region, Spec, World, facts_of,
                          format_option)
from symreg.language.statements import (Assignment, EdgeDecl, EnvironmentDecl, OptionDecl,
                                        RegionDecl, Source, StartDecl, Statement, SuccessorsDecl,
                                        TaskDecl, WorldDecl)

if TYPE_CHECKING:
    from lark import Token


def check(statements: list[Statement], source: Source, default_name: str) -> Spec:
    """The spec the statements declare; ``default_name`` names a world without ``world``."""
    return _Checker(statements, source).spec(default_name)


class _Checker:
    def __init__(self, statements: list[Statement], source: Source):
        self.source = source
        self.statements = statements
        self.p_closed: dict[str, tuple[float, Token]] = {}   # door -> probability, its token

    # ----- errors ----------------------------------------------------------------------------
    def error(self, message: str, line: int, column: int) -> SpecError:
        return self.source.error(message, line, column)

    def at(self, token: Token, message: str) -> SpecError:
        return self.error(message, token.line, token.column)

    def undeclared(self, token: Token, what: str, declared) -> SpecError:
        # 0.5: one character off in a two-character name (`r6` for `r5`) is still a suggestion
        close = difflib.get_close_matches(str(token), list(declared), n=1, cutoff=0.5)
        hint = f"; did you mean `{close[0]}`?" if close else ""
        return self.at(token, f"{what} `{token}` is not declared{hint}")

    # ----- the whole -------------------------------------------------------------------------
    def spec(self, default_name: str) -> Spec:
        name = self.single(WorldDecl, "`world`", required=False)
        regions = self.regions()
        start = self.region_ref(self.single(StartDecl, "`start`", required=True).region, regions)
        edges, door_decls = self.passages(regions)
        doors = self.doors(door_decls, regions)
        self.check_namespace(regions, doors)
        patterns = self.patterns(regions, edges)
        task = self.single(TaskDecl, "`task`", required=True)
        automaton = self.automaton(task.formula)
        world_doors = tuple(Door(d, frozenset(seen), self.p_closed.get(d, (None,))[0])
                            for d, (_, seen) in doors.items())
        facts = facts_of(edges.values(), world_doors, patterns.values())
        environments = tuple(self.environment(stmt, facts, regions)
                             for stmt in self.of(EnvironmentDecl))
        self.check_task_labels(task.formula, automaton, regions)
        world = World(str(name.name) if name else default_name, tuple(regions.values()), start,
                      tuple(edges.values()), world_doors, tuple(patterns.values()),
                      str(task.formula)[1:-1], environments, where_possible=task.where_possible)
        return Spec(world, automaton, self.source.path)

    def of(self, kind: type) -> list:
        return [s for s in self.statements if isinstance(s, kind)]

    def single(self, kind: type, what: str, required: bool):
        stmts = self.of(kind)
        if len(stmts) > 1:
            raise self.at(stmts[1].keyword,
                          f"{what} is given twice (first at line {stmts[0].keyword.line})")
        if required and not stmts:
            raise self.error(f"{what} is missing; every world needs exactly one", 1, 1)
        return stmts[0] if stmts else None

    # ----- regions and passages ----------------------------------------------------------------
    def regions(self) -> dict[str, Region]:
        regions: dict[str, Region] = {}
        for stmt in self.of(RegionDecl):
            labels = frozenset(str(t) for t in stmt.labels)
            point = self.point(*stmt.at) if stmt.at else None
            for token in stmt.names:
                if token in regions:
                    raise self.at(token, f"region `{token}` is declared twice")
                regions[str(token)] = Region(str(token), labels, point)
        return regions

    def point(self, x: Token, y: Token) -> tuple[float, float]:
        for token in (x, y):
            if not math.isfinite(float(token)):
                raise self.at(token, f"coordinate `{token}` is not a finite number")
        return float(x), float(y)

    def region_ref(self, token: Token, regions) -> str:
        if token not in regions:
            raise self.undeclared(token, "region", regions)
        return str(token)

    def cost(self, stmt: EdgeDecl) -> int:
        if stmt.cost is None:
            raise self.at(stmt.target, "this passage has no cost; add `cost N` with N a "
                                       "non-negative integer")
        text = str(stmt.cost)
        if not text.lstrip("+").isdigit():
            kind = "negative" if text.startswith("-") else "not an integer"
            raise self.at(stmt.cost, f"cost `{_short(text)}` is {kind}; costs are non-negative "
                                     "integers")
        return self.integer(stmt.cost, "cost")

    def integer(self, token: Token, what: str) -> int:
        """Digits as an int; so many that sums of them could not be printed is an error."""
        digits = str(token).lstrip("+")
        if len(digits) > MAX_DIGITS:
            raise self.at(token, f"{what} `{_short(digits)}` has {len(digits)} digits; "
                                 f"at most {MAX_DIGITS} are allowed")
        return int(digits)

    def passages(self, regions) -> tuple[dict[tuple[str, str], Edge], list]:
        """All edges in file order (door edges included), keyed by (source, target)."""
        edges: dict[tuple[str, str], Edge] = {}
        where: dict[tuple[str, str], int] = {}
        stmts = self.of(EdgeDecl)
        for stmt in stmts:
            source = self.region_ref(stmt.source, regions)
            target = self.region_ref(stmt.target, regions)
            weight = self.cost(stmt)
            door = None if stmt.door is None else str(stmt.door.name)
            pairs = [(source, target)]
            if stmt.two_way and target != source:  # a <-> a is one loop
                pairs.append((target, source))
            for pair in pairs:
                if pair in edges:
                    raise self.at(stmt.source, f"the passage {pair[0]} -> {pair[1]} is declared "
                                               f"twice (first at line {where[pair]})")
                where[pair] = stmt.source.line
                edges[pair] = Edge(*pair, weight, door)
        return edges, [stmt.door for stmt in stmts if stmt.door is not None]

    def doors(self, door_decls, regions) -> dict[str, tuple[Token, set[str]]]:
        """Door name -> its first token and the extra regions that reveal it."""
        doors: dict[str, tuple[Token, set[str]]] = {}
        for decl in door_decls:
            _, extra = doors.setdefault(str(decl.name), (decl.name, set()))
            extra.update(self.region_ref(t, regions) for t in decl.seen_at)
            if decl.p_closed is not None:
                self.chance(decl.name, decl.p_closed)
        return doors

    def chance(self, door: Token, token: Token) -> None:
        """Record a door's chance of being closed; every line of the door that gives one
        must give the same."""
        value = float(token)
        if not 0 <= value <= 1:
            raise self.at(token, f"probability `{_short(str(token))}` is not between 0 and 1")
        first = self.p_closed.setdefault(str(door), (value, token))
        if first[0] != value:
            raise self.at(token, f"door `{door}` is closed with probability {first[1]} at "
                                 f"line {first[1].line}; a door has one probability")

    def check_namespace(self, regions, doors) -> None:
        """Regions and doors share one namespace; environment names must differ among themselves.

        Environments may repeat a door's name (docs/language.md, "Names"): the motivating example
        names an environment after its door (`wall`); environments are only named on the command
        line, where no ambiguity arises.
        """
        for name, (token, _) in doors.items():
            if name in regions:
                raise self.at(token, f"`{name}` names both a region and a door")
        seen: dict[str, Token] = {}
        for stmt in self.of(EnvironmentDecl):
            token = stmt.name
            if token in seen:
                raise self.at(token, f"environment `{token}` is declared twice "
                                     f"(first at line {seen[token].line})")
            seen[str(token)] = token

    # ----- patterns --------------------------------------------------------------------------
    def option(self, option: OptionDecl, regions) -> frozenset[str]:
        return frozenset(self.region_ref(t, regions) for t in option.regions)

    def patterns(self, regions, edges) -> dict[str, Pattern]:
        patterns: dict[str, Pattern] = {}
        for stmt in self.of(SuccessorsDecl):
            token = stmt.region
            region = self.region_ref(token, regions)
            if region in patterns:
                raise self.at(token, f"region `{region}` has two `successors` statements")
            out = [e for e in edges.values() if e.source == region]
            gated = [e for e in out if e.door is not None]
            if gated:
                raise self.at(token, f"`{region}` has successor patterns, so its passage to "
                                     f"{gated[0].target} cannot also be a door")
            options = []
            for decl in stmt.options:
                option = self.option(decl, regions)
                if option in options:
                    raise self.at(decl.brace, f"the successor set {format_option(option)} "
                                              f"of `{region}` is given twice")
                for t in decl.regions:
                    if (region, str(t)) not in edges:
                        raise self.at(t, f"the pattern names `{t}`, but there is no edge "
                                         f"{region} -> {t} to give its cost")
                options.append(option)
            used = frozenset().union(*options)
            for e in out:
                if e.target not in used:
                    raise self.at(token, f"the passage {region} -> {e.target} is in none of "
                                         f"`{region}`'s successor sets, so it could never be used")
            patterns[region] = Pattern(region, tuple(options))
        return patterns

    # ----- the task --------------------------------------------------------------------------
    def automaton(self, token: Token) -> TaskAutomaton:
        try:
            return translate(str(token)[1:-1])
        except TaskError as error:
            raise self.error(error.message, token.line, token.column + 1 + error.offset) from None

    def check_task_labels(self, token: Token, automaton: TaskAutomaton, regions) -> None:
        """A proposition of the task must label some region."""
        labels = set().union(*(r.labels for r in regions.values()))
        for ap in automaton.aps:
            if ap not in labels:
                close = difflib.get_close_matches(ap, sorted(labels), n=1)
                hint = f"; did you mean `{close[0]}`?" if close else ""
                raise self.error(f"the proposition `{ap}` of the task labels no region{hint}",
                                 token.line, token.column + 1 + max(str(token).find(ap) - 1, 0))

    # ----- environments ----------------------------------------------------------------------
    def environment(self, stmt: EnvironmentDecl, facts: tuple[Fact, ...], regions) -> Environment:
        index = {f.name: i for i, f in enumerate(facts)}
        values = Values(facts, stmt.default)
        assigned: set[str] = set()
        for a in stmt.assignments:
            token = a.fact
            if token not in index:
                raise self.undeclared(token, "door or pattern region", index)
            if token in assigned:
                raise self.at(token, f"`{token}` is given twice in environment `{stmt.name}`")
            assigned.add(str(token))
            self.fact_value(a, values, index[token], regions)
        missing = values.unset()
        if missing:
            raise self.at(stmt.name, f"environment `{stmt.name}` leaves {_and(missing)} unset")
        return values.environment(str(stmt.name))

    def fact_value(self, a: Assignment, values: Values, i: int, regions) -> None:
        """Give fact ``i`` the assigned value, or say why it is no value of that fact."""
        token, fact = a.fact, values.facts[i]
        if isinstance(a.value, DoorValue):
            if fact.kind != "door":
                raise self.at(token, f"`{token}` is a pattern region; give its pattern as "
                                     "`= N` or `= {...}`")
            values.give(i, a.value)
            return
        if fact.kind != "pattern":
            raise self.at(token, f"`{token}` is a door; give it as `open` or `closed`")
        if isinstance(a.value, OptionDecl):
            option = self.option(a.value, regions)
            if not values.give(i, PatternSet(option)):
                raise self.at(a.value.brace, f"{{{', '.join(sorted(option))}}} is not one of "
                                             f"`{token}`'s successor sets")
            return
        number = self.integer(a.value, "pattern index")
        if not values.give(i, PatternNumber(number)):
            raise self.at(a.value, f"`{token}` has {len(fact.domain)} successor sets; "
                                   f"pattern {number} does not exist")


def _short(text: str) -> str:
    return text if len(text) <= 24 else text[:20] + "..."


def _and(items: list[str]) -> str:
    quoted = [f"`{i}`" for i in items]
    return quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " and " + quoted[-1]
