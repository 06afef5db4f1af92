"""Compact storage for large explicit systems: the mappings of
:class:`~proactive_logic.model.system.ExplicitSystem`, kept as arrays.

A million-state system held as Python dictionaries of frozensets of names
takes several gigabytes; here each relation is one CSR pair of numpy arrays
(row offsets and target indices, rows in the state order of the file) and a
state is built when it is read.  Both classes are read-only
:class:`~collections.abc.Mapping` values, so every consumer of an explicit
system (the engines, the exports, the pictures) reads them as it reads
dictionaries.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from fractions import Fraction
from typing import Iterator, Sequence

import numpy as np

from .system import Atoms, ExplicitState, StateName


class CompactStates(Mapping):
    """``name -> ExplicitState``: names in file order, atom sets, Des by value index."""

    def __init__(self, names: Sequence[StateName], index: dict[StateName, int], atoms: Sequence[Atoms],
                 des_values: Sequence[Fraction], des_index: np.ndarray) -> None:
        self.names, self.index, self._atoms = names, index, atoms
        self._des_values, self._des_index = des_values, des_index

    def __getitem__(self, name: StateName) -> ExplicitState:
        i = self.index[name]
        return ExplicitState(name, self._atoms[i], self._des_values[self._des_index[i]])

    def __iter__(self) -> Iterator[StateName]:
        return iter(self.names)

    def __len__(self) -> int:
        return len(self.names)

    def __contains__(self, name: object) -> bool:
        return name in self.index

    def des_denominator(self) -> int:
        """The least common denominator of every Des value."""
        return math.lcm(*(v.denominator for v in self._des_values)) if self._des_values else 1

    def des_in_unit_interval(self) -> bool:
        return all(0 <= v <= 1 for v in self._des_values)


class CompactRelation(Mapping):
    """``source name -> frozenset of target names`` for the sources listed.

    ``offsets`` has one entry per state plus one (CSR row pointers over the
    state order), ``targets`` the target indices; ``listed`` marks the
    sources the file lists (an action's map lists the states where it is
    applicable, so a listed source is never empty there)."""

    def __init__(self, states: CompactStates, offsets: np.ndarray, targets: np.ndarray, listed: np.ndarray) -> None:
        self._names, self._index = states.names, states.index
        self._offsets, self._targets, self._listed = offsets, targets, listed
        self._count = int(listed.sum())

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(offsets, targets, listed)``: what the constructor takes with the states."""
        return self._offsets, self._targets, self._listed

    def __getitem__(self, name: StateName) -> frozenset[StateName]:
        i = self._index[name]
        if not self._listed[i]:
            raise KeyError(name)
        names = self._names
        return frozenset(names[j] for j in self._targets[self._offsets[i]:self._offsets[i + 1]].tolist())

    def get(self, name, default=None):
        i = self._index.get(name)
        if i is None or not self._listed[i]:
            return default
        names = self._names
        return frozenset(names[j] for j in self._targets[self._offsets[i]:self._offsets[i + 1]].tolist())

    def __contains__(self, name: object) -> bool:
        i = self._index.get(name) if isinstance(name, str) else None
        return i is not None and bool(self._listed[i])

    def __iter__(self) -> Iterator[StateName]:
        names = self._names
        return (names[i] for i in np.flatnonzero(self._listed).tolist())

    def __len__(self) -> int:
        return self._count
