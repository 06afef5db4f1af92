"""Files shipped with the package: the logic programs and the built-in scenarios.

In a source checkout they are read from ``encodings/`` and ``examples/``; an
installed package carries copies as ``proactive_logic.encodings`` and
``proactive_logic.builtin``.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..errors import InputError

_SOURCE = Path(__file__).resolve().parents[2]  # the checkout: proactive_logic/io/ -> ../..


def _find(source_dir: str, package: str, name: str, probe: str | None = None) -> Path:
    local = _SOURCE / source_dir / name
    if (local / probe if probe else local).exists():
        return local
    packaged = Path(str(resources.files(package).joinpath(name)))
    if (packaged / probe if probe else packaged).exists():
        return packaged
    raise InputError(None, None, f"{source_dir}/{name} is not installed with proactive-logic")


def encoding(name: str) -> Path:
    """An ASP encoding: ``encoding("asp/eqm.lp")``."""
    return _find("encodings", "proactive_logic.encodings", name)


def builtin_scenario(name: str = "hiking") -> Path:
    """The built-in scenario directory (``examples/NAME``)."""
    return _find("examples", "proactive_logic.builtin", name, "scenario.toml")
