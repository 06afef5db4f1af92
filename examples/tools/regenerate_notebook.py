"""Regenerate the stored outputs of examples/hiking.ipynb, or check they are current.

    python examples/tools/regenerate_notebook.py           # execute the notebook, store its outputs (exit 0)
    python examples/tools/regenerate_notebook.py --check   # exit 1 if the stored outputs are not current

Run it from anywhere (the notebook is executed in ``examples/``, as it
expects), with the test extra installed (``pip install -e '.[test]'``: nbclient,
nbformat, ipykernel).  The notebook runs in a fresh ``python3`` kernel, top to
bottom; an error in a cell (or a cell taking over TIMEOUT seconds, or the kernel
dying) stops the script with exit 2 and writes nothing.

The file written is the same, byte for byte, on every run: what varies from run
to run is left out or replaced by a fixed text (:func:`normalise`) -- the
execution timing metadata (not recorded), the Python version in the kernel's
metadata (dropped), solver times printed (``in 0.04 s`` becomes ``in … s``),
temporary paths and object addresses (none are printed today; they would become
``<tmp>`` and ``0x…``); stream outputs of a cell are merged, so how the kernel
happened to split them does not matter.  The notebook fixes the width its tables
are fitted to in its first code cell, so the terminal the script runs in does
not matter either.

The check (:func:`differences`, which ``tests/test_notebook.py`` also uses)
compares every code cell's outputs: text exactly, pictures by their MIME type,
and byte for byte when the stored picture was made by the same library version
as the new one (``Matplotlib version...`` in the PNG, ``Matplotlib v...`` in an
SVG); a picture from another matplotlib may differ in its bytes without being
out of date.
"""

from __future__ import annotations

import argparse
import base64
import difflib
import hashlib
import json
import re
import struct
import sys
import tempfile
from pathlib import Path

NOTEBOOK = Path(__file__).resolve().parent.parent / "hiking.ipynb"
COMMAND = "python examples/tools/regenerate_notebook.py"
TIMEOUT = 900  # seconds a cell may take
IMAGES = ("image/png", "image/svg+xml", "image/jpeg")

_TEXT_RULES = [
    (re.compile(r"\bin(\s+)\d+(?:\.\d+)?(\s+)s\b"), r"in\1…\2s"),  # times: "checked by clingo in 0.04 s", maybe wrapped
    (re.compile(r" at 0x[0-9a-fA-F]+"), " at 0x…"),                 # object addresses in reprs
]


def _tmp_rule() -> tuple[re.Pattern, str]:
    roots = sorted({tempfile.gettempdir(), str(Path(tempfile.gettempdir()).resolve())}, key=len, reverse=True)
    return re.compile("(?:" + "|".join(re.escape(r) for r in roots) + r")/[^\s'\"]*"), "<tmp>"


def normalise_text(text: str) -> str:
    """``text`` with what varies from run to run replaced by a fixed text."""
    for pattern, fixed in [*_TEXT_RULES, _tmp_rule()]:
        text = pattern.sub(fixed, text)
    return text


def normalise(nb):
    """The executed notebook ``nb``, in place, made the same on every run (see the module's doc)."""
    nb.metadata.get("language_info", {}).pop("version", None)
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        if cell.cell_type != "code":
            continue
        for out in cell.outputs:
            if out.output_type == "stream":
                out.text = normalise_text(out.text)
            elif out.output_type in ("execute_result", "display_data"):
                for mime, value in out.data.items():
                    if mime.startswith("text/") and isinstance(value, str):
                        out.data[mime] = normalise_text(value)
    return nb


def execute(path: Path = NOTEBOOK):
    """The notebook at ``path``, executed top to bottom in its own directory and normalised.

    Raises nbclient's ``CellExecutionError`` when a cell fails."""
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
    NotebookClient(nb, timeout=TIMEOUT, kernel_name="python3", record_timing=False, coalesce_streams=True,
                   resources={"metadata": {"path": str(Path(path).parent)}}).execute()
    return normalise(nb)


def write(nb, path: Path = NOTEBOOK) -> None:
    import nbformat

    nbformat.validate(nb)
    nbformat.write(nb, path)


def _png_software(data: str) -> str | None:
    raw = base64.b64decode(data)
    at = 8
    while at + 8 <= len(raw):
        size, kind = struct.unpack(">I4s", raw[at:at + 8])
        if kind == b"tEXt":
            key, _, value = raw[at + 8:at + 8 + size].partition(b"\0")
            if key == b"Software":
                return value.decode("latin-1")
        if kind == b"IEND":
            break
        at += 12 + size
    return None


def producer(mime: str, data: str) -> str | None:
    """What made the picture (e.g. ``Matplotlib version3.11.2, ...``), when it says."""
    try:
        if mime == "image/png":
            return _png_software(data)
        if mime == "image/svg+xml":
            found = re.search(r"Matplotlib v[\w.+-]+", data)
            return found.group(0) if found else None
    except (ValueError, struct.error):
        return None
    return None


def _shown(output, against=None) -> list[str]:
    """An output as lines to compare; a picture is compared by its bytes only when ``against``
    (the same output in the other notebook) was made by the same producer."""
    kind = output.get("output_type")
    if kind == "stream":
        return [f"[{output.get('name')}]", *output.get("text", "").split("\n")]
    if kind == "error":
        return [f"[error] {output.get('ename')}: {output.get('evalue')}"]
    lines = [f"[{kind}]"]
    other = (against or {}).get("data", {}) if (against or {}).get("output_type") == kind else {}
    for mime in sorted(output.get("data", {})):
        value = output["data"][mime]
        if not isinstance(value, str):  # e.g. application/json
            lines.extend([f"{mime}:", json.dumps(value, sort_keys=True)])
        elif mime in IMAGES:
            who = producer(mime, value)
            same_maker = who is not None and mime in other and producer(mime, other[mime]) == who
            digest = f"{len(value)} characters, sha256 {hashlib.sha256(value.encode()).hexdigest()[:16]}" if same_maker else "present"
            lines.append(f"{mime}: {digest}")
        else:
            lines.extend([f"{mime}:", *value.split("\n")])
    return lines


def _cell_lines(cell, other_cell) -> list[str]:
    outs, others = cell.get("outputs", []), other_cell.get("outputs", [])
    lines = []
    for i, out in enumerate(outs):
        lines.extend(_shown(out, others[i] if i < len(others) else None))
    return lines


def differences(stored, fresh) -> list[str]:
    """Where the stored notebook's outputs differ from a fresh execution's (both normalised),
    one message a code cell, with a diff; empty when the stored outputs are current."""
    found = []
    stored_code = [c for c in stored.cells if c.cell_type == "code"]
    fresh_code = [c for c in fresh.cells if c.cell_type == "code"]
    if [c.source for c in stored_code] != [c.source for c in fresh_code]:
        return ["the code cells themselves differ (was the notebook executed from another file?)"]
    for n, (old, new) in enumerate(zip(stored_code, fresh_code), 1):
        before, after = _cell_lines(old, new), _cell_lines(new, old)
        if before != after:
            first = (old.source.strip().splitlines() or [""])[0]
            diff = "\n".join(difflib.unified_diff(before, after, "stored", "now", lineterm="", n=2))
            found.append(f"code cell {n} ({first[:60]}):\n{diff}")
    return found


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="only compare the stored outputs with a fresh execution; exit 1 if they differ")
    parser.add_argument("notebook", nargs="?", type=Path, default=NOTEBOOK, help=f"default: {NOTEBOOK}")
    args = parser.parse_args(argv)

    import nbformat
    from nbclient import exceptions

    try:
        fresh = execute(args.notebook)
    except (exceptions.CellExecutionError, exceptions.CellTimeoutError, exceptions.DeadKernelError) as e:
        print(f"{args.notebook}: a cell failed, nothing written\n{e}", file=sys.stderr)
        return 2
    if args.check:
        found = differences(nbformat.read(args.notebook, as_version=4), fresh)
        if found:
            print("\n\n".join(found), file=sys.stderr)
            print(f"\nthe stored outputs of {args.notebook} are not current: run `{COMMAND}`", file=sys.stderr)
            return 1
        print(f"{args.notebook}: the stored outputs are current")
        return 0
    write(fresh, args.notebook)
    print(f"{args.notebook}: outputs stored")
    return 0


if __name__ == "__main__":
    sys.exit(main())
