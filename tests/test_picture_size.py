"""Pictures sized for a page (issue 16, item 9): about 17 cm wide with no text under 8 pt,
no empty margins, long atoms folded, the same bytes for the same input, and a legend
that says what an unheeded robot action and a state with no arrow out mean."""

from __future__ import annotations

import importlib.util
import json
import re
import struct
import xml.etree.ElementTree as ET

import pytest

from conftest import ROOT
from proactive_logic.cli import main
from proactive_logic.picture import dot, draw
from proactive_logic.picture.overlays import run_overlay
from proactive_logic.picture.scene import build_scene

SVG_NS = "{http://www.w3.org/2000/svg}"
PAGE_PT = (453, 518)          # 6.3 to 7.2 in: 16 to 18 cm
SMALLEST_PT = 8


def svg_size(path) -> tuple[float, float]:
    root = ET.parse(path).getroot()
    return tuple(float(root.get(k).removesuffix("pt")) for k in ("width", "height"))


def svg_font_sizes(path) -> list[float]:
    """The size of every text of the SVG, in pt at the picture's own size (the viewBox is in pt)."""
    root = ET.parse(path).getroot()
    assert root.get("viewBox") == f"0 0 {root.get('width').removesuffix('pt')} {root.get('height').removesuffix('pt')}"
    sizes = []
    for t in root.iter(f"{SVG_NS}text"):
        found = re.search(r"font-size:\s*([\d.]+)px", t.get("style", ""))
        assert found, f"a text without a font size: {t.text!r}"
        sizes.append(float(found.group(1)))
    return sizes


def svg_words(path) -> str:
    """Every text of the SVG, joined and with its spaces normalised: folded lines read as one."""
    root = ET.parse(path).getroot()
    return " ".join(" ".join(t.text or "" for t in root.iter(f"{SVG_NS}text")).split())


def png_size(path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def wide_system(path):
    """An explicit system of 30 states: one layer of 12 with long names and long atoms, then 12, then 5."""
    states = {"start": {"atoms": ["home"], "des": "1"}}
    free = {"start": []}
    for i in range(12):
        middle, end = f"middle_state_number_{i}", f"end{i}"
        states[middle] = {"atoms": [f"a_rather_long_atom_name_for_testing({i},{i + 1},somewhere_far_away)", f"x{i}",
                                    "shared_but_not_everywhere"], "des": f"{i / 11:.2f}"}
        states[end] = {"atoms": [f"y{i}", f"z({i})"], "des": "0.5"}
        free["start"].append(middle)
        free[middle] = [end]
    for i in range(5):
        states[f"tail{i}"] = {"atoms": [f"t{i}"], "des": "0"}
        free[f"end{i}"] = [f"tail{i}"]
    path.write_text(json.dumps({"format": "proactive-logic/explicit-system@1", "states": states, "free_run": free,
                                "horizon": 1}))
    return path


@pytest.fixture(scope="module")
def pictures(tmp_path_factory):
    """``proactive graph`` of the built-in hiking scenario: the free-run and the Table 4 run."""
    out = tmp_path_factory.mktemp("pictures")
    for name, argv in {"hiking.svg": [], "hiking.png": [], "hiking.dot": [], "t4.svg": ["--run", "table4"],
                       "t4.png": ["--run", "table4"], "t4.dot": ["--run", "table4"],
                       "t4-again.svg": ["--run", "table4"]}.items():
        assert main(["graph", *argv, "-o", str(out / name)]) == 0
    return out


@pytest.fixture(scope="module")
def scenes(hiking, hiking_pipeline, tmp_path_factory):
    from proactive_logic.scenario.loading import load

    run = hiking.scenario.run("table4")
    overlay = run_overlay(hiking, hiking_pipeline, run, 2)
    wide = load(wide_system(tmp_path_factory.mktemp("wide") / "wide.json"))
    return {"free-run": build_scene(hiking.system, hiking.state("s0"), "hiking: the free-run from s0"),
            "table4": build_scene(hiking.system, overlay[0].state, "hiking: observed run table4", overlay,
                                  "observed run table4, the robot's choices in mode integrated (K = 2)"),
            "wide": build_scene(wide.system, wide.state("start"), "wide: the free-run from start")}


@pytest.mark.parametrize("name", ["hiking.svg", "t4.svg"])
def test_the_hiking_pictures_are_a_page_wide_with_8_pt_text(pictures, name):
    width, height = svg_size(pictures / name)
    assert PAGE_PT[0] <= width <= PAGE_PT[1]
    assert height <= 11 * 72                                   # and no taller than a page
    sizes = svg_font_sizes(pictures / name)
    assert len(sizes) > 40 and min(sizes) >= SMALLEST_PT
    assert "<use" not in (pictures / name).read_text()         # text is text, not glyphs


@pytest.mark.parametrize("name", ["hiking", "t4"])
def test_the_png_is_the_svg_at_200_dpi(pictures, name):
    width_pt, height_pt = svg_size(pictures / f"{name}.svg")
    width_px, height_px = png_size(pictures / f"{name}.png")
    assert draw.DPI == 200
    assert width_px == round(width_pt / 72 * draw.DPI) and height_px == round(height_pt / 72 * draw.DPI)
    assert 1260 <= width_px <= 1440                            # 6.3 to 7.2 in at 200 dpi


@pytest.mark.parametrize("which", ["free-run", "table4", "wide"])
def test_no_text_is_small_cut_off_or_out_of_its_box_and_no_margin_is_empty(scenes, which):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.patches import FancyBboxPatch
    from matplotlib.transforms import Bbox

    fig = draw.figure(scenes[which])
    renderer = FigureCanvasAgg(fig).get_renderer()
    width_in = fig.get_size_inches()[0]
    assert 6.3 <= width_in <= 7.2
    (ax,) = fig.axes
    texts = [t for t in [*ax.texts, *fig.texts] if t.get_visible() and t.get_text().strip()]
    assert min(t.get_fontsize() for t in texts) >= SMALLEST_PT
    page = fig.bbox
    extents = [t.get_window_extent(renderer) for t in texts]
    for t, box in zip(texts, extents):  # nothing is cut off at the picture's edges
        assert page.x0 - 0.5 <= box.x0 and box.x1 <= page.x1 + 0.5, t.get_text()
        assert page.y0 - 0.5 <= box.y0 and box.y1 <= page.y1 + 0.5, t.get_text()
    drawn = Bbox.union(extents + [a.get_window_extent(renderer) for a in [*ax.patches, *ax.lines, *ax.images]])
    inch = fig.dpi
    assert drawn.x0 - page.x0 <= 0.1 * inch and page.x1 - drawn.x1 <= 0.1 * inch        # no empty margins
    assert drawn.y0 - page.y0 <= 0.1 * inch and page.y1 - drawn.y1 <= 0.1 * inch
    boxes = [p.get_window_extent(renderer) for p in ax.patches if isinstance(p, FancyBboxPatch) and p.get_zorder() == 2]
    assert len(boxes) == len(scenes[which].nodes)
    for t, extent in zip(texts, extents):  # a state's name, Des and atoms are inside its box: long ones folded
        if t.get_zorder() == 3:
            assert any(b.x0 - 1 <= extent.x0 and extent.x1 <= b.x1 + 1 and b.y0 - 1 <= extent.y0 and extent.y1 <= b.y1 + 1
                       for b in boxes), t.get_text()


def test_long_atoms_are_folded_into_lines(scenes):
    fig = draw.figure(scenes["wide"])
    lines = [t.get_text() for t in fig.axes[0].texts if t.get_zorder() == 3]
    assert "a_rather_long_atom_name_for_testing(0,1,somewhere_far_away)" not in lines
    assert any(line.startswith("a_rather_long_atom_") for line in lines)
    assert any(line.startswith("  ") and "somewhere" in line for line in lines)  # continued, indented


def test_the_legend_says_what_an_unheeded_warning_and_a_dead_end_mean(pictures):
    words = svg_words(pictures / "t4.svg")
    assert "warn the human of the weather now, effect seen in 2 steps (not heeded)" in words  # s2.0' -> s3.0
    assert "not heeded: the human ignored the robot's warning or message; the run goes on as the free-run" in words
    assert "the robot's action, done now, to the state it leads to" in words
    assert "no arrow out: the end of the free-run (a dead end: nothing follows)" in words
    free = svg_words(pictures / "hiking.svg")
    assert "no arrow out: the end of the free-run" in free and "not heeded" not in free  # only what is drawn


def test_the_robots_warning_at_the_end_of_the_run_leads_somewhere(scenes):
    """Table 4: the warning at s2.0' is not heeded (s3.0 follows s2.0' as without it); the warning at s3.0,
    the run's last state, is drawn to its result -- Des 0 there, a false alarm while the weather is still
    cloudy -- and on from it to time 4, where the human stays at home (Des 1) in hail or rain."""
    scene = scenes["table4"]
    by_name = {n.name: n for n in scene.nodes}
    name_of = {n.key: n.name for n in scene.nodes}
    unheeded = [e for e in scene.edges if e.heeded is False]
    assert [(name_of[e.source], name_of[e.target]) for e in unheeded] == [("s2.0'", "s3.0")]
    assert unheeded[0].label.endswith(" (not heeded)")
    heeded = [e for e in scene.edges if e.heeded is True]
    assert [(name_of[e.source], name_of[e.target]) for e in heeded] == [("s1.0", "s2.0'")]  # HIRR's gather
    (robot,) = [e for e in scene.edges if e.kind == "robot"]
    assert name_of[robot.source] == "s3.0" and re.fullmatch(r"u\d+", name_of[robot.target])
    result = by_name[name_of[robot.target]]
    assert "warned(user)" in result.atoms and result.des == 0
    after = [by_name[name_of[e.target]] for e in scene.edges if e.source == result.key]
    assert len(after) == 2 and all(n.des == 1 and "warned(user)" in n.atoms and "outside(user)" not in n.atoms
                                   for n in after)
    assert all(n.layer == 4 for n in scene.dead_ends)   # the end of the scenario's clock, nothing else


def test_the_same_input_gives_the_same_bytes(pictures, scenes):
    assert (pictures / "t4.svg").read_bytes() == (pictures / "t4-again.svg").read_bytes()
    for fmt in ("svg", "png", "dot"):
        assert draw.render(scenes["table4"], fmt) == draw.render(scenes["table4"], fmt)


def test_a_larger_system_stays_a_page_wide(tmp_path):
    spec = importlib.util.spec_from_file_location("generate_scenario", ROOT / "benchmarks" / "generate_scenario.py")
    generate_scenario = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(generate_scenario)
    generated = generate_scenario.generate(tmp_path / "generated", objects=4, clock=3)  # 39 states, 12 at t = 3
    wide = wide_system(tmp_path / "wide.json")
    for name, argv in {"generated.svg": [str(generated)], "wide.svg": [str(wide), "--state", "start"]}.items():
        assert main(["graph", *argv, "-o", str(tmp_path / name)]) == 0
        width, _ = svg_size(tmp_path / name)
        assert PAGE_PT[0] <= width <= PAGE_PT[1]
        assert min(svg_font_sizes(tmp_path / name)) >= SMALLEST_PT
    assert "middle_state_number_11" in svg_words(tmp_path / "wide.svg").replace("_ ", "_")  # folded names read back


def test_dot_is_sized_for_a_page_with_folded_labels(pictures):
    text = (pictures / "t4.dot").read_text()
    assert 'size="7,9.5";' in text and "rankdir=TB;" in text
    for label in re.findall(r'\[label="([^"]*)"', text):  # the states' labels
        assert all(len(line) <= dot.DOT_ATOM_CHARS for line in label.split("\\n"))
    for label in re.findall(r', label="([^"]*)"\]', text):  # the edges'
        assert all(len(line) <= dot.DOT_LABEL_CHARS for line in label.split("\\n"))
    assert "(not heeded)" in text and "not heeded: the human ignored the robot's warning or message" in text
    assert "no arrow out: the end of the free-run" in (pictures / "hiking.dot").read_text()
