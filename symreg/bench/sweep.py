"""The sweep: which configurations a benchmark runs, in which order."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

from symreg.errors import SymregError
from symreg.worlds.generate import FAMILIES, capacity

# What names one run: a row of the CSV is keyed by these.
RUN_KEY = ("family", "size", "doors", "scale", "seed", "engine", "backend", "method",
           "tie_break", "where_possible", "anytime")


@dataclass
class BenchConfig:
    family: str = "city"
    sizes: list = field(default_factory=lambda: [4])    # ints; movingai: map names
    doors: list[int] = field(default_factory=lambda: [4])
    seeds: list[int] = field(default_factory=lambda: [0])
    engines: list[str] = field(default_factory=lambda: ["symbolic"])
    backends: list[str] = field(default_factory=lambda: ["cudd"])
    methods: list[str] = field(default_factory=lambda: ["exact"])
    timeout: float = 300.0
    memory_limit_mb: Optional[float] = None   # kill a run whose RSS exceeds this
    paired: bool = False   # pair sizes[i] with doors[i] instead of every size with every count
    scales: list[int] = field(default_factory=lambda: [1])   # every cost multiplied by each
    tie_break: Optional[str] = None   # as asked (None: the default); a row's "ties" as applied
    where_possible: bool = False   # owe every world's task only where possible
    anytime: Optional[float] = None   # the exact method's --time-limit (seconds), if any
    gap: Optional[float] = None       # and its --gap

    def runs(self) -> list[dict]:
        """The configurations, in run order (seeds innermost): door counts that do not fit a
        size are skipped, the explicit engine runs once whatever the backends."""
        if self.family not in FAMILIES:
            raise SymregError(f"unknown world family {self.family!r}; choose one of "
                              f"{', '.join(FAMILIES)}")
        if self.paired and len(self.sizes) != len(self.doors):
            raise SymregError(f"--paired needs as many sizes as door counts "
                              f"(got {len(self.sizes)} and {len(self.doors)})")
        if self.timeout <= 0:
            raise SymregError(f"the timeout must be positive (got {self.timeout})")
        pairs = (list(zip(self.sizes, self.doors)) if self.paired
                 else [(s, d) for s in self.sizes for d in self.doors])
        engines = []
        for engine in self.engines:
            if engine == "explicit":
                engines.append(("explicit", "-"))
            else:
                engines += [(engine, b) for b in self.backends]
        runs = []
        for size, doors in pairs:
            if doors > capacity(self.family, size) or doors < 0:
                continue
            for scale in self.scales:
                for engine, backend in dict.fromkeys(engines):
                    for method in self.methods:
                        for seed in self.seeds:
                            runs.append({"family": self.family, "size": size, "doors": doors,
                                         "scale": scale, "seed": seed, "engine": engine,
                                         "backend": backend, "method": method,
                                         "tie_break": self.tie_break,
                                         "where_possible": self.where_possible,
                                         "anytime": self.anytime, "gap_asked": self.gap})
        return runs
