import json
import shutil

from conftest import HIKING
from proactive_logic.cli import main


def test_every_cell_of_the_papers_tables_matches(capsys):
    assert main(["reproduce", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    tables = {c["table"] for c in out["cells"]}
    assert tables == {"table2", "table3", "table4"}
    assert out["mismatches"] == 0 and len(out["cells"]) == 28
    assert all(c["match"] for c in out["cells"])


def test_a_mismatch_is_reported_and_exits_1(tmp_path, capsys):
    target = tmp_path / "hiking"
    shutil.copytree(HIKING, target)
    paper = target / "paper_tables.toml"
    text = paper.read_text()
    old = 'hirr = [{ action = "gather(water_bottle)", degree = "0.5" }]'
    assert old in text
    paper.write_text(text.replace(old, 'hirr = [{ action = "gather(water_bottle)", degree = "0.6" }]'))
    assert main(["reproduce", str(target)]) == 1
    out = capsys.readouterr().out
    assert any(line.rstrip().endswith("| NO") for line in out.splitlines()) and "1 mismatch\n" in out
