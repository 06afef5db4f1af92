"""examples/hiking.ipynb runs top to bottom (nbclient), with no error, and is shipped
with its outputs, the current ones (examples/tools/regenerate_notebook.py stores them).

The notebook is executed once in the whole run (the first test); the second test
reads the stored file only."""

import ast
import json
import base64
import importlib.util
import struct

from conftest import ROOT

NOTEBOOK = ROOT / "examples" / "hiking.ipynb"
SCRIPT = ROOT / "examples" / "tools" / "regenerate_notebook.py"


def _regenerate():
    spec = importlib.util.spec_from_file_location("regenerate_notebook", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _stored():
    import nbformat

    return nbformat.read(NOTEBOOK, as_version=4)


def test_the_hiking_notebook_runs_and_its_stored_outputs_are_current():
    regenerate = _regenerate()
    fresh = regenerate.execute(NOTEBOOK)  # a failing cell raises nbclient's CellExecutionError
    outputs = [o for c in fresh.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    text = "".join(o.get("text", "") for o in outputs if o.get("output_type") == "stream")
    assert "identical: every part of the scenario" in text and "0 mismatches" in text and "proved:" in text and "refuted:" in text
    assert "violated: !(!did(warn)" in text and "holds: !(!did(warn)" in text
    assert any("image/png" in o.get("data", {}) for o in outputs)

    found = regenerate.differences(_stored(), fresh)
    assert not found, ("\n\n".join(found) + f"\n\nthe stored outputs of examples/hiking.ipynb are not current: "
                                            f"run `{regenerate.COMMAND}`")


def _shows_something(source: str) -> bool:
    """The cell prints, displays, or ends in an expression whose value is shown (no ``;``)."""
    tree = ast.parse(source)
    calls = {n.func.id for n in ast.walk(tree) if isinstance(n, ast.Call) and isinstance(n.func, ast.Name)}
    last = tree.body[-1] if tree.body else None
    return bool(calls & {"print", "display"}) or (isinstance(last, ast.Expr) and not source.rstrip().endswith(";"))


def _png_size(data: str) -> tuple[int, int]:
    raw = base64.b64decode(data)
    assert raw[:8] == b"\x89PNG\r\n\x1a\n" and raw[12:16] == b"IHDR"
    return struct.unpack(">II", raw[16:24])


def test_the_stored_notebook_has_its_outputs_and_the_state_graph():
    nb = _stored()
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert [c.execution_count for c in code] == list(range(1, len(code) + 1)), "not executed top to bottom"
    showing = [c for c in code if _shows_something(c.source)]
    assert len(showing) >= 9
    silent = [c.source.splitlines()[0] for c in showing if not c.get("outputs")]
    assert not silent, f"code cells stored without their outputs: {silent}; run `{_regenerate().COMMAND}`"
    assert not [o for c in code for o in c.outputs if o.output_type == "error"]
    assert not [c for c in code if "execution" in c.metadata], "timing metadata stored"
    (graph,) = [c for c in code if "pl.draw(hiking, run=" in c.source]
    pictures = [o for o in graph.outputs if o.output_type == "display_data" and "image/png" in o.data]
    assert len(pictures) == 1, "the state graph (section 6) is not stored as a picture a repository preview shows"
    width, height = _png_size(pictures[0].data["image/png"])
    assert width >= 800 and height >= 300, (width, height)


def test_the_notebook_uses_only_the_top_level():
    """docs/api.md's façade is enough: the notebook imports nothing below ``proactive_logic``
    and runs no command in a subprocess."""
    cells = json.loads(NOTEBOOK.read_text())["cells"]
    code = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
    assert "import proactive_logic as pl" in code
    assert "proactive_logic." not in code and "subprocess" not in code
