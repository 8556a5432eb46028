# SPDX-License-Identifier: MIT
"""Hostile and absurd input (issue 18): each gets one clear line naming file (and line), never a
crash, a hang or a traceback; a long run stops on SIGTERM."""

import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import DATA, run_cli

M = '<module name="a" cell="0 0 0"/>'
# (description, line of the error or None for a file-level one, words of the error)
CASES = {
    "far_position": (
        '<ussr>\n<robot>\n<module name="a" position="1e9 0 0.1"/>\n</robot>\n</ussr>',
        3,
        "more than 10000 m from the origin",
    ),
    "far_cell": ('<ussr>\n<robot>\n<module name="a" cell="1e10 0 0"/>\n</robot>\n</ussr>', 3, "from the origin"),
    "far_offset": (
        '<ussr>\n<robot offset="1e9 0 0">\n<module name="a" cell="0 0 0"/>\n</robot>\n</ussr>',
        3,
        "from the origin",
    ),
    "huge_gravity": (
        f'<ussr><world gravity="1e300"/><robot>{M}</robot></ussr>',
        1,
        "world.gravity must be in [-1000, 1000] m/s^2",
    ),
    "tiny_dt": (f'<ussr><world dt="1e-9"/><robot>{M}</robot></ussr>', 1, "world.dt must be in [1e-06, 0.05] s"),
    "tinier_dt": (f'<ussr><world dt="1e-300"/><robot>{M}</robot></ussr>', 1, "world.dt must be in"),
    "huge_seed": (
        f'<ussr>\n<run seed="1e300"/>\n<robot>{M}</robot></ussr>',
        2,
        "seed: expected an integer in [0, 2^53]",
    ),
    "seed_2_64": (
        f'<ussr>\n<run seed="18446744073709551616"/>\n<robot>{M}</robot></ussr>',
        2,
        "seed: expected an integer",
    ),
    "world_in_module": (
        '<ussr>\n<robot>\n<module cell="0 0 0">\n<world/>\n</module>\n</robot>\n</ussr>',
        4,
        "<world> inside <module>",
    ),
    "duplicate_attribute": (
        '<ussr>\n<robot>\n<module cell="0 0 0" cell="2 0 0"/>\n</robot>\n</ussr>',
        3,
        "attribute 'cell' given twice",
    ),
    "atron_mtran_6cm": (
        '<ussr>\n<robot>\n<module name="a" cell="0 0 0"/>\n'
        '<module name="m" type="MTRAN" position="0.06 0 0.056"/>\n</robot>\n</ussr>',
        4,
        "overlaps",
    ),
    "parameters_dev_zero": (
        f'<ussr>\n<parameters file="/dev/zero"/>\n<robot>{M}</robot></ussr>',
        2,
        "not a regular file",
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_absurd_input_is_one_clear_line(tmp_path, case):
    text, line, words = CASES[case]
    (tmp_path / "bad.xml").write_text(text)
    r = run_cli("run", "bad.xml", "--duration", "0.1", cwd=tmp_path)
    err = r.stderr.strip()
    assert r.returncode == 2 and r.stdout == "", err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert (f"bad.xml:{line}:" if line else "bad.xml:") in err and words in err, err


def test_a_fifo_or_a_device_is_refused_without_reading_it(tmp_path):
    os.mkfifo(tmp_path / "p.toml")  # opening a FIFO to read it would block until a writer came
    (tmp_path / "fifo.xml").write_text(f'<ussr><parameters file="p.toml"/><robot>{M}</robot></ussr>')
    r = run_cli("run", "fifo.xml", cwd=tmp_path)
    assert r.returncode == 2 and "not a regular file" in r.stderr
    r = run_cli("run", "/dev/zero", cwd=tmp_path)  # a description that is a device
    assert r.returncode == 2 and "not a regular file" in r.stderr
    sim = (DATA / "legacy_simulation.xml").read_text().replace("legacy_snake.xml", "/dev/urandom")
    (tmp_path / "legacy.xml").write_text(sim)
    r = run_cli("run", "legacy.xml", cwd=tmp_path)
    assert r.returncode == 2 and "MORPHOLOGY_LOCATION '/dev/urandom'" in r.stderr and "not a regular file" in r.stderr


def test_sigterm_stops_a_long_run_at_once(tmp_path):
    # a 1 us step: 1000 s of simulated time are a billion steps, far more than the test waits for
    (tmp_path / "slow.xml").write_text(f'<ussr><world dt="1e-6"/><run duration="1000"/><robot>{M}</robot></ussr>')
    p = subprocess.Popen(
        [sys.executable, "-m", "ussr.cli", "run", "slow.xml", "--quiet"],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(3.0)  # usually well into the run; on a slow machine the signal may come during startup
    assert p.poll() is None  # a billion steps: it cannot have ended by itself
    p.send_signal(signal.SIGTERM)
    out, err = p.communicate(timeout=120)  # slices of 2000 steps: it stops within milliseconds
    # in the run, the CLI's handler reports the interruption; before it is installed, SIGTERM's default
    # ends the process: either way it stops, whatever the load
    assert (p.returncode == 130 and "interrupted" in err) or p.returncode == -signal.SIGTERM, (p.returncode, err)


def test_a_seed_out_of_range_is_a_clear_error():
    import ussr

    for seed in (-1, 2**64, 1e300, 1.5):
        with pytest.raises(ValueError, match="seed must be an integer in"):
            ussr.Simulation("two-wheeler", seed=seed, controllers=False)
    r = run_cli("run", "two-wheeler", "--seed", str(2**64))
    assert r.returncode == 2 and "seed must be an integer" in r.stderr and "Traceback" not in r.stderr


HOSTILE_NAMES = ["<!--<script>", "</script>", "a&b>c\u2028\u2029<!--"]


def _hostile_page(tmp_path):
    import ussr
    from ussr.recording import load_recording
    from ussr.viewer.page import build_page

    cells = ("0 0 0", "1 1 0", "2 0 0")
    xml = (
        "<ussr><robot>"
        + "".join(
            f'<module name="{n.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")}" cell="{c}"/>'
            for n, c in zip(HOSTILE_NAMES, cells)
        )
        + "</robot></ussr>"
    )
    with ussr.Simulation(
        ussr._core.parse_description(xml, "hostile.xml"), controllers=False, record=tmp_path / "h.rec"
    ):
        pass
    return build_page(load_recording(tmp_path / "h.rec"))


def test_module_names_cannot_break_out_of_the_replay_pages_data(tmp_path):
    import json
    import re

    page = _hostile_page(tmp_path)
    m = re.search(r'<script type="application/json" id="ussr-data">(.*?)</script>', page, re.S)
    data = m.group(1)
    # no '<' at all: neither "</script>" nor "<!--" (which, before a "<script>", makes the browser
    # ignore the next "</script>") can appear, so the element ends where the template ends it
    assert not set(data) & {"<", ">", "&", "\u2028", "\u2029"}
    assert [mod["name"] for mod in json.loads(data)["modules"]] == HOSTILE_NAMES  # the data round-trips


def test_the_replay_page_of_hostile_module_names_starts_in_a_browser(tmp_path):
    from ussr.viewer import Browser

    page = tmp_path / "h.html"
    page.write_text(_hostile_page(tmp_path), encoding="utf-8")
    with Browser(320, 240) as b:
        b.open_viewer(page)  # raises if the viewer did not start
        names = b.evaluate("JSON.parse(document.getElementById('ussr-data').textContent).modules.map(m => m.name)")
        assert names == HOSTILE_NAMES and b.errors == []


# found by fuzz/ (the description and legacy harnesses): bytes that are not UTF-8 reached Python in
# an error message or a module's strings, and pybind11's UTF-8 decoding raised UnicodeDecodeError
NOT_UTF8 = {
    "ours": (b'<ussr>\n<robot>\n<module name="a" type="ATRON rubber\xb1\x96" cell="0 0 0"/>\n</robot>\n</ussr>', 3),
    "name": (b'<ussr>\n<robot>\n<module name="\xff" cell="0 0 0"/>\n</robot>\n</ussr>', 3),
    "legacy": (b"<MODULES>\n<MODULE>\n<ID>0</ID>\n<TYPE>ATRON</TYPE>\n<NAME>a\xd2</NAME>\n</MODULE>\n</MODULES>", 5),
    "surrogate": (b'<ussr>\n<robot>\n<module name="\xed\xa0\x80" cell="0 0 0"/>\n</robot>\n</ussr>', 3),
}


@pytest.mark.parametrize("case", sorted(NOT_UTF8))
def test_text_that_is_not_utf8_is_a_description_error_with_its_line(tmp_path, case):
    import ussr
    from ussr.errors import DescriptionError

    data, line = NOT_UTF8[case]
    (tmp_path / "bad.xml").write_bytes(data)
    with pytest.raises(DescriptionError, match=f"bad.xml:{line}: text that is not valid UTF-8"):
        ussr._core.load_description(str(tmp_path / "bad.xml"))
    r = run_cli("run", "bad.xml", "--duration", "0.1", cwd=tmp_path)
    assert r.returncode == 2 and len(r.stderr.splitlines()) == 1 and "Traceback" not in r.stderr, r.stderr


def test_a_latin1_file_that_says_so_still_loads(tmp_path):
    import ussr

    (tmp_path / "l1.xml").write_bytes(
        b'<?xml version="1.0" encoding="ISO-8859-1"?>\n'
        b'<ussr><robot><module name="caf\xe9" cell="0 0 0"/></robot></ussr>'
    )
    assert [m.name for m in ussr._core.load_description(str(tmp_path / "l1.xml")).modules] == ["caf\u00e9"]
