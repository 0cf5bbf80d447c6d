"""Signals and behaviour switching: pure Python, testable without MuJoCo.

Contract:
  * `SignalFilter` low-passes each named signal, x_f(t) = a x(t) + (1 - a) x_f(t-1) per network
    step (the first value passes unfiltered);
  * `Switcher` applies a network's switching rules: while behaviour `from` is active, a rule
    whose signal stays above (or below) its threshold for `for_steps` consecutive steps
    switches to behaviour `to`; every counter restarts after a switch, and a rule of another
    behaviour never counts. `update(filtered)` returns the new behaviour's name or None;
    `fired` is the rule of the last switch.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..ir import SwitchRule


class SignalFilter:
    def __init__(self, lowpass: Sequence[float]):
        self.lowpass = list(lowpass)
        self.values: list[float | None] = [None] * len(self.lowpass)

    def update(self, raw: Sequence[float]) -> list[float | None]:
        for i, (x, a) in enumerate(zip(raw, self.lowpass)):
            prev = self.values[i]
            self.values[i] = x if prev is None else a * x + (1 - a) * prev
        return self.values


class Switcher:
    def __init__(self, rules: Sequence[SwitchRule], signal_names: Sequence[str], start: str):
        self.rules = tuple(rules)
        self.signal = [list(signal_names).index(rule.signal) for rule in self.rules]
        self.counters = [0] * len(self.rules)
        self.current = start
        self.fired: SwitchRule | None = None

    def update(self, filtered: Sequence[float | None]) -> str | None:
        for r, rule in enumerate(self.rules):
            if rule.source != self.current:
                self.counters[r] = 0
                continue
            value = filtered[self.signal[r]]
            hit = value is not None and (
                (rule.above is not None and value > rule.above) or
                (rule.below is not None and value < rule.below))
            self.counters[r] = self.counters[r] + 1 if hit else 0
            if self.counters[r] >= rule.for_steps:
                self.current = rule.target
                self.fired = rule
                self.counters = [0] * len(self.counters)
                return rule.target
        return None
