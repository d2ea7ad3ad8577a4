"""Statistics of a sweep's results: how often a plating was breached, with its confidence interval.

``breach_probability(df, "outer")`` over the ``ok`` cases of ``collsim.read_results(DIR)`` whose side
has that plating (the breach column is null where it does not): the fraction breached and its
Clopper–Pearson ("exact") binomial confidence interval (``scipy.stats.binomtest``), which keeps
its coverage for few cases and for fractions near 0 or 1, where the normal approximation does not.
"""
from __future__ import annotations

from dataclasses import dataclass

import pandas as pd
from scipy.stats import binomtest

PLATINGS = {"outer": "outer shell", "inner": "inner hull"}


@dataclass(frozen=True)
class BreachProbability:
    plating: str            # "outer" or "inner"
    breached: int           # ok cases breached
    cases: int              # ok cases whose side has that plating
    probability: float      # breached / cases (NaN without cases)
    low: float              # confidence interval [low, high]
    high: float
    confidence: float

    def text(self) -> str:
        name = PLATINGS[self.plating]
        if not self.cases:
            return f"{name} breach: no ok case has a side with an {name} that can rupture"
        return (f"{name} breached in {self.breached} of {self.cases} ok cases: p = {self.probability:.4g} "
                f"({100 * self.confidence:g} % CI {self.low:.4g} … {self.high:.4g}, Clopper–Pearson)")


def breach_probability(df: pd.DataFrame, plating: str = "outer", confidence: float = 0.95) -> BreachProbability:
    """The fraction of ``ok`` cases in which the plating ("outer" or "inner") was breached, with its
    binomial confidence interval; cases whose side has no such plating do not count."""
    if plating not in PLATINGS:
        raise ValueError(f"plating must be one of {', '.join(PLATINGS)}, not {plating!r}")
    col = f"{plating}_breach"
    flags = df.loc[df.status == "ok", col].dropna() if col in df else pd.Series([], dtype=bool)
    n, k = int(flags.size), int(flags.astype(bool).sum())
    if n == 0:
        return BreachProbability(plating, 0, 0, float("nan"), float("nan"), float("nan"), confidence)
    ci = binomtest(k, n).proportion_ci(confidence_level=confidence, method="exact")
    return BreachProbability(plating, k, n, k / n, float(ci.low), float(ci.high), confidence)
