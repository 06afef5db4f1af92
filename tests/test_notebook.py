"""examples/hiking.ipynb runs top to bottom (nbclient), with no error."""

from conftest import ROOT


def test_the_hiking_notebook_runs():
    import nbformat
    from nbclient import NotebookClient

    path = ROOT / "examples" / "hiking.ipynb"
    nb = nbformat.read(path, as_version=4)
    NotebookClient(nb, timeout=900, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}}).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    text = "".join(o.get("text", "") for o in outputs if o.get("output_type") == "stream")
    assert "identical: every part of the scenario" in text and "0 mismatches" in text and "proved:" in text and "refuted:" in text
    assert "violated: !(!did(warn)" in text and "holds: !(!did(warn)" in text
    assert any("image/svg+xml" in o.get("data", {}) for o in outputs)
