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


def _packaged(package: str) -> Path | None:
    try:
        return Path(str(resources.files(package)))
    except ModuleNotFoundError:  # a source checkout that is not installed: no copies
        return None


def encoding(name: str) -> Path:
    """An ASP encoding: ``encoding("asp/eqm.lp")``."""
    return _find("encodings", "proactive_logic.encodings", name)


def builtin_scenario(name: str = "hiking") -> Path:
    """The built-in scenario directory (``examples/NAME``)."""
    return _find("examples", "proactive_logic.builtin", name, "scenario.toml")


def builtin_examples() -> dict[str, Path]:
    """Every built-in example by name: the scenarios (a ``scenario.toml``) and
    the plain PDDL examples of ``recognize`` (a ``domain.pddl``)."""
    found: dict[str, Path] = {}
    for root in (_SOURCE / "examples", _packaged("proactive_logic.builtin")):
        if root is not None and root.is_dir():
            for d in sorted(root.iterdir()):
                if d.name not in found and ((d / "scenario.toml").is_file() or (d / "domain.pddl").is_file()):
                    found[d.name] = d
    return found


def resolve(text: str | Path) -> Path:
    """A path as given, or a built-in example by name: ``hiking`` is the built-in
    scenario's directory and ``breakfast/domain.pddl`` a file of the built-in
    ``breakfast``, unless a file or directory of that name exists here (a path
    wins over a name)."""
    path = Path(text)
    if path.exists() or path.is_absolute() or not path.parts:
        return path
    home = builtin_examples().get(path.parts[0])
    if home is None:
        return path
    inside = home.joinpath(*path.parts[1:])
    return inside if inside.exists() else path


def missing() -> str:
    """The problem of a path that names nothing: neither here nor built in."""
    return f"no such file or directory, nor a built-in example of that name ({', '.join(builtin_examples())})"
