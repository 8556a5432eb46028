# SPDX-License-Identifier: MIT
"""Terrain (docs/description-format.md, <terrain>): height fields from inline rows, CSV, .npy and PNG
files; one-line errors for bad terrain; the recording and the pages carry it; the quadruped walks up
its slope with its controllers."""

import json
import math
import re
import urllib.request
import zipfile

import numpy as np
import pytest
from PIL import Image

import ussr
from conftest import run_cli
from ussr.recording import RecordingError, load_recording
from ussr.viewer.page import page_data


def describe(tmp_path, terrain: str, robot: str = '<module cell="0 0 0"/>'):
    path = tmp_path / "t.xml"
    path.write_text(f"<ussr>\n<terrain>\n{terrain}\n</terrain>\n<robot>{robot}</robot></ussr>\n")
    return path


def load(tmp_path, terrain: str, **kw) -> ussr.Model:
    return ussr._core.load_description(str(describe(tmp_path, terrain, **kw)))


def error(tmp_path, terrain: str) -> str:
    with pytest.raises(ussr.DescriptionError) as e:
        load(tmp_path, terrain)
    return str(e.value)


def heightfield(file: str, extra: str = "") -> str:
    return f'<heightfield position="1 2 0.01" size="0.4 0.3" file="{file}" {extra}/>'


# ---- height field data -------------------------------------------------------------------------


def test_height_fields_read_the_same_from_inline_rows_csv_npy_and_png(tmp_path):
    grid = np.array([[0, 10, 20, 30], [40, 50, 60, 70], [80, 90, 100, 255]], np.uint8)
    metres = grid / 255.0 * 0.05
    (tmp_path / "h.csv").write_text(
        "# heights [m]\n\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in metres)
    )
    np.save(tmp_path / "h.npy", metres)
    np.save(tmp_path / "f.npy", np.asfortranarray(metres))
    np.save(tmp_path / "i.npy", grid.astype(np.int16))
    Image.fromarray(grid, mode="L").save(tmp_path / "h.png")
    Image.fromarray(grid.astype(np.uint16) * 257).save(tmp_path / "h16.png")  # 16-bit, 65535 = white
    Image.fromarray(np.stack([grid, np.full_like(grid, 255)], axis=2), mode="LA").save(tmp_path / "la.png")
    inline = "; ".join(" ".join(repr(float(v)) for v in row) for row in metres)
    sources = [
        f'<heightfield position="1 2 0.01" size="0.4 0.3" heights="{inline}"/>',
        heightfield("h.csv"),
        heightfield("h.npy"),
        heightfield("f.npy"),
        heightfield("i.npy", 'height_scale="0.000196078431372549"'),
        heightfield("h.png", 'height_scale="0.05"'),
        heightfield("h16.png", 'height_scale="0.05"'),
        heightfield("la.png", 'height_scale="0.05"'),
    ]
    for src in sources:
        t = load(tmp_path, src).terrain[0]
        assert t.shape == ussr.TerrainShape.heightfield and (t.rows, t.cols) == (3, 4), src
        assert np.asarray(t.heights).reshape(3, 4) == pytest.approx(metres, abs=1e-9), src
        assert list(t.size) == pytest.approx([0.4, 0.3, 0.1])  # the default thickness
    # like a map: row 0 is the +y edge, columns run along +x; heights are above the field's z
    t = load(tmp_path, heightfield("h.png", 'height_scale="0.05"')).terrain
    assert ussr.terrain_height(t, 1 - 0.2, 2 + 0.15) == pytest.approx(0.01)
    assert ussr.terrain_height(t, 1 + 0.2, 2 - 0.15) == pytest.approx(0.01 + 0.05)
    assert ussr.terrain_height(t, 1 + 0.2, 2 + 0.15) == pytest.approx(0.01 + 30 / 255 * 0.05)
    assert ussr.terrain_height(t, 3, 3) == -math.inf


def test_bad_height_field_files_are_one_line_errors_naming_the_file(tmp_path):
    (tmp_path / "text.png").write_text("not an image")
    png = tmp_path / "ok.png"
    Image.fromarray(np.zeros((4, 4), np.uint8), mode="L").save(png)
    (tmp_path / "cut.png").write_bytes(png.read_bytes()[:40])
    Image.fromarray(np.zeros((4, 4, 3), np.uint8), mode="RGB").save(tmp_path / "rgb.png")
    Image.fromarray(np.zeros((3, 2000), np.uint8), mode="L").save(tmp_path / "wide.png")
    Image.fromarray(np.zeros((600, 600), np.uint8), mode="L").save(tmp_path / "many.png")
    np.save(tmp_path / "cube.npy", np.zeros((2, 2, 2)))
    np.save(tmp_path / "big.npy", np.zeros((2, 2), ">f8"))
    np.save(tmp_path / "text.npy", np.array([["a", "b"], ["c", "d"]]))
    (tmp_path / "short.npy").write_bytes((tmp_path / "cube.npy").read_bytes()[:-8])
    np.save(tmp_path / "nan.npy", np.array([[0, 0], [0, np.nan]]))
    (tmp_path / "ragged.csv").write_text("0,0,0\n0,0\n")
    (tmp_path / "word.csv").write_text("0 0\n0 x\n")
    cases = {
        heightfield("missing.png"): "<heightfield> file 'missing.png': cannot open file (missing or unreadable)",
        heightfield("text.png", 'height_scale="1"'): "file 'text.png': not a PNG image",
        heightfield("cut.png", 'height_scale="1"'): "file 'cut.png': not a readable PNG image",
        heightfield("rgb.png", 'height_scale="1"'): "file 'rgb.png': not a readable PNG image (libpng: a colour image",
        heightfield(
            "wide.png", 'height_scale="1"'
        ): "a 2000 x 3 image, larger than a height field may be (at most 1024",
        heightfield("many.png", 'height_scale="1"'): "600 x 600 samples, more than a height field may have",
        heightfield("ok.png"): "an image needs height_scale",
        heightfield("cube.npy"): "a height field needs a 2-D array",
        heightfield("big.npy"): "a big-endian .npy array",
        heightfield("text.npy"): "heights must be floats or integers",
        heightfield("short.npy"): "file 'short.npy': a .npy array of shape (2, 2, 2)",
        heightfield("nan.npy"): "value at row 1, column 1 is not finite",
        heightfield("ragged.csv"): "file 'ragged.csv': line 2 has 2 values, line 1 has 3",
        heightfield("word.csv"): "file 'word.csv': line 2: expected a number, got 'x'",
        heightfield("h.tif"): "a .png, .npy or .csv file",
        heightfield("."): "a .png, .npy or .csv file",
    }
    for src, want in cases.items():
        msg = error(tmp_path, src)
        assert want in msg and "\n" not in msg, (src, msg)
        assert msg.startswith(f"{tmp_path / 't.xml'}:3: <heightfield>"), msg
    # "short.npy" above has a 3-D header; a 2-D one cut short says how many bytes it needs
    np.save(tmp_path / "two.npy", np.zeros((2, 2)))
    (tmp_path / "two.npy").write_bytes((tmp_path / "two.npy").read_bytes()[:-8])
    assert "its shape (2, 2) needs 32" in error(tmp_path, heightfield("two.npy"))


def test_bad_terrain_attributes_are_one_line_errors_naming_element_and_attribute(tmp_path):
    cases = {
        '<box position="0 0 0" size="1 1 nan"/>': "t.xml:3: <box> size: expected a number, got 'nan'",
        '<box position="0 0 0" size="1 -1 1"/>': "<box> size: every extent must be in (0, 1000] m, got '1 -1 1'",
        '<box position="0 0" size="1 1 1"/>': "<box> position: expected 3 numbers, got '0 0'",
        '<box position="0 0 0" size="1 1 1" yaw_deg="10" rotation="1 0 0 0"/>': "<box> give yaw_deg or rotation",
        '<box position="0 0 0" size="1 1 1" rotation="1 1 0 0"/>': "<box> rotation: not a unit quaternion",
        '<box position="0 0 0" size="1 1 1" height="1"/>': "<box>: unknown attribute 'height' (allowed: name, "
        "position, yaw_deg, material, friction, size, rotation)",
        '<slope position="0 0 0" width="1" angle_deg="10"/>': '<slope> needs length="METRES"',
        '<slope position="0 0 0" length="1e9" width="1" angle_deg="10"/>': "<slope> length: expected a length in (0, 1000]",  # noqa: E501
        '<slope position="0 0 0" length="1" width="1" angle_deg="10" height="1"/>': "give exactly one of angle_deg and height",  # noqa: E501
        '<steps position="0 0 0" count="0" rise="1" run="1" width="1"/>': "<steps> count: expected an integer in [1, 1000]",  # noqa: E501
        '<steps position="0 0 0" count="900" rise="2" run="0.1" width="1"/>': "<steps> are 90 m long and 1800 m high",
        '<heightfield position="0 0 0" size="1 1" heights="0 0; 0 0" height_scale="0"/>': "<heightfield> height_scale",
        '<heightfield position="0 0 0" size="1 1" heights="0 0; 0 0" thickness="-1"/>': "<heightfield> thickness",
        '<heightfield position="0 0 0" size="1 1" heights="0 0; 0 2000"/>': "height 2000 m at row 1, column 1",
        '<box position="0 0 0" size="1 1 1" material="lava"/>': "<box> material: unknown ground material 'lava'; known:",  # noqa: E501
        '<box position="0 0 1e5" size="1 1 1"/>': "<box> position: more than 10000 m from the origin",
        "<rock/>": "unknown element <rock> in <terrain> (expected <box>, <slope>, <steps> or <heightfield>)",
    }
    for src, want in cases.items():
        msg = error(tmp_path, src)
        assert want in msg and "\n" not in msg, (src, msg)
    # a <parameters> after <terrain>, and attributes of <terrain> itself
    with pytest.raises(ussr.DescriptionError, match="<parameters> must come before <world>, <comm>, <terrain>"):
        ussr.parse_description(
            '<ussr><terrain/><parameters file="x.toml"/><robot><module cell="0 0 0"/></robot></ussr>'
        )
    with pytest.raises(ussr.DescriptionError, match="<terrain>: unknown attribute 'size'"):
        ussr.parse_description('<ussr><terrain size="1"/><robot><module cell="0 0 0"/></robot></ussr>')
    # on the command line: one line, exit status 2
    r = run_cli("run", str(describe(tmp_path, heightfield("missing.csv"))), "--duration", "0.1")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "file 'missing.csv'" in r.stderr, r.stderr


def test_huge_height_fields_are_refused_before_they_are_stored(tmp_path):
    row = " ".join(["0"] * 513)
    msg = error(tmp_path, f'<heightfield position="0 0 0" size="1 1" heights="{"; ".join([row] * 513)}"/>')
    assert (
        "<heightfield> heights: row 512: 512 rows of 513 values so far, more than a height field may have "
        "(at most 1024 along a side and 262144 in all)"
    ) in msg
    # several fields of the largest size: at most four together
    np.save(tmp_path / "full.npy", np.zeros((512, 512), np.float32))
    msg = error(tmp_path, "\n".join([heightfield("full.npy")] * 5))
    assert "t.xml:7: <heightfield> makes the height fields more than 1048576 samples together" in msg
    # a model built in code is checked by validate
    model = ussr.parse_description('<ussr><robot><module cell="0 0 0"/></robot></ussr>')
    t = ussr.TerrainPiece()
    t.shape, t.rows, t.cols, t.heights = ussr.TerrainShape.heightfield, 2000, 2, [0.0] * 4000
    model.terrain = [t]
    with pytest.raises(ussr.DescriptionError, match="terrain piece 0: a height field needs 2 to 1024 rows"):
        ussr.validate(model)


# ---- the core's view of it -----------------------------------------------------------------------


def test_robots_rest_on_the_terrain_under_them_and_pieces_take_the_grounds_material(tmp_path):
    m = ussr.parse_description(
        '<ussr><world ground="ice" friction="0.05"/><terrain>'
        '<box position="0 0 0.025" size="0.3 0.3 0.05"/><box position="3 0 0.5" size="1 1 1" friction="0.4"/></terrain>'
        '<robot name="a"><module cell="0 0 0"/></robot><robot name="b"><module cell="20 0 0"/></robot></ussr>'
    )
    assert m.modules[0].pose.pos[2] == pytest.approx(0.05 + 0.056)  # 1 mm above the box
    assert m.modules[1].pose.pos[2] == pytest.approx(0.056)  # off the terrain: on the ground, as ever
    assert [(t.material.name, t.material.friction) for t in m.terrain] == [("ice", 0.05), ("ice", 0.4)]
    with ussr.Simulation(m, controllers=False) as sim:
        sim.run(1.0)
        assert sim.module_positions[0, 2] == pytest.approx(0.05 + 0.0532, abs=0.002)


# ---- recording and pages -------------------------------------------------------------------------


def test_the_recording_carries_the_terrain_to_the_replay_and_live_pages(tmp_path):
    rec_path = tmp_path / "q.rec"
    with ussr.Simulation("quadruped-slope", seed=1, controllers=False, record=rec_path) as sim:
        sim.run(0.2)
        model = sim.model
        view = sim.view(open_browser=False)
        with urllib.request.urlopen(view.url, timeout=60) as r:
            live = r.read().decode()
    rec = load_recording(rec_path)
    assert [t["shape"] for t in rec.terrain] == ["wedge", "box"]
    for got, t in zip(rec.terrain, model.terrain):
        assert got["pos"] == pytest.approx(list(t.pose.pos)) and got["rot"] == pytest.approx(list(t.pose.rot))
        assert got["size"] == pytest.approx(list(t.size)) and got["material"] == "wood"
        assert got["element"] in ("slope", "box") and got["name"] in ("slope", "plateau")
    assert page_data(rec)["terrain"] == rec.terrain
    data = json.loads(live.split('id="ussr-data">', 1)[1].split("</script>", 1)[0])
    assert data["terrain"] == rec.terrain
    # a height field's samples go along
    hf = tmp_path / "hf.rec"
    with ussr.Simulation(
        describe(tmp_path, '<heightfield position="0 0 0" size="1 1" heights="0 0.01; 0.02 0.03"/>'),
        controllers=False,
        record=hf,
    ) as sim:
        sim.run(0.1)
    t = load_recording(hf).terrain[0]
    assert (t["shape"], t["rows"], t["cols"], t["heights"]) == ("heightfield", 2, 2, [0, 0.01, 0.02, 0.03])


@pytest.mark.parametrize(
    "change, message",
    [
        (lambda t: t.__setitem__("shape", "cone"), "terrain[0]: needs a 'shape' of box, heightfield, wedge"),
        (lambda t: t.__setitem__("pos", [0, 0]), "terrain[0]: 'pos' must be 3 finite numbers"),
        (lambda t: t.__setitem__("size", [1, 0, 1]), "terrain[0]: 'size' must be positive"),
        (
            lambda t: t.update(shape="heightfield", rows=2, cols=2, heights=[0, 0, 0]),
            "terrain[0]: 'heights' must be 2 x 2 finite numbers",
        ),
        (lambda t: t.update(shape="heightfield", rows=10**6, cols=10**6, heights=[]), "terrain[0]: 'rows' and 'cols'"),
    ],
)
def test_damaged_terrain_in_a_recording_is_a_recording_error(tmp_path, change, message):
    good = tmp_path / "good.rec"
    with ussr.Simulation(
        describe(tmp_path, '<box position="0 0 -0.5" size="1 1 1"/>'), controllers=False, record=good
    ) as sim:
        sim.run(0.1)
    bad = tmp_path / "bad.rec"
    with zipfile.ZipFile(good) as src, zipfile.ZipFile(bad, "w") as dst:
        for info in src.infolist():
            data = src.read(info)
            if info.filename == "header.json":
                h = json.loads(data)
                change(h["terrain"][0])
                data = json.dumps(h).encode()
            dst.writestr(info, data)
    with pytest.raises(RecordingError, match=re.escape(f"header.json: {message}")):
        load_recording(bad)


# ---- the bundled quadruped on its slope, with its controllers --------------------------------------


def test_the_quadruped_walks_up_its_slope_with_its_controllers():
    with ussr.Simulation("quadruped-slope", seed=1) as sim:
        sim.run(0.5)  # set down level, it tips onto the slope
        start = sim.center_of_mass.copy()
        atron_radius = 0.055
        for _ in range(10):
            sim.run(2.0)
            # the legs stand on the slope: no centre closer to the surface under it than a radius
            # (less the polyhedron's 2 mm), none floating above it once it rests
            legs = sim.module_positions[4:]
            gap = legs[:, 2] - [ussr.terrain_height(sim.model.terrain, x, y) for x, y, _ in legs]
            assert gap.min() > atron_radius - 0.004, gap
        assert all(m.controller_alive for m in sim.modules) and not sim.faults
        moved = sim.center_of_mass - start
    # uphill along +y (measured: 24 cm and 3.1 cm up in 19.5 s, about 0.13 m up per metre, tan 10 degrees = 0.18
    # less what the robot's own tilt takes back)
    assert moved[1] > 0.15
    assert moved[2] == pytest.approx(moved[1] * math.tan(math.radians(10)), abs=0.015)


def test_the_replay_page_draws_every_kind_of_piece(tmp_path):
    from test_viewer import pixels
    from ussr.viewer import Browser, write_page

    scene = describe(
        tmp_path,
        """
      <box position="0.2 0.25 0.02" size="0.2 0.2 0.04" rotation="0.9238795 0 0 0.3826834" material="wood"/>
      <slope position="-0.2 0 0" yaw_deg="180" length="0.3" width="0.3" angle_deg="15" material="wood"/>
      <steps position="0 -0.2 0" yaw_deg="-90" count="3" rise="0.01" run="0.08" width="0.3" material="wood"/>
      <heightfield position="0.3 -0.2 0" size="0.3 0.3" heights="0 0.02 0; 0.02 0.04 0.02; 0 0.02 0" material="wood"/>""",  # noqa: E501
    )
    with ussr.Simulation(scene, controllers=False, record=tmp_path / "s.rec"):
        pass
    page = write_page(load_recording(tmp_path / "s.rec"), tmp_path / "s.html")
    with Browser(480, 320) as b:
        b.open_viewer(page, fragment="ui=0&el=60&zoom=0.35")
        stats = b.evaluate("ussrViewer.seek(0)")
        assert stats["terrain"] == 6 and stats["modules"] == 1  # the steps are three boxes
        img = pixels(b.screenshot())
        assert b.errors == []
    r, g, bl = img[..., 0], img[..., 1], img[..., 2]
    wood = (r > g + 15) & (g > bl + 15) & (r > 90)  # brown, in light or shade
    assert wood.mean() > 0.02, wood.mean()
