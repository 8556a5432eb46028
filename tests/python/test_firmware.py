# SPDX-License-Identifier: MIT
"""Controllers as firmware: cross-compilation for the atmega128 and cortex-m3 from the installed
package (sizes against the parts, portability warnings, clear errors), and firmware in the loop:
the AVR builds on simulated MCUs (simavr) in lockstep with the simulator, over real sockets."""

import json
import os
import re
import subprocess
from pathlib import Path

import pytest
import ussr
from conftest import DATA, robot_xml, run_cli
from ussr.learning.trial import RewardSupervisor, TrialSpec, build_model
from ussr.firmware import BRIDGE, build_firmware, find_source, read_stats, targets

PROBE = DATA / "controllers" / "fil_probe.c"
BUNDLED = ["car", "walker", "snake", "idle", "learner"]  # learner: one program for mode=action and mode=table
# what the bundled controllers may use of each part: the rest is the stack's (the learner's peaks at
# about 500 bytes on the atmega128) and room for controllers to grow
BUDGET = {"atmega128": {"flash": 32 * 1024, "ram": 2560}, "cortex-m3": {"flash": 32 * 1024, "ram": 5 * 1024}}


@pytest.fixture(scope="module", autouse=True)
def firmware_cache(tmp_path_factory):
    """One compiled SDK per target for the whole module, outside the user's cache."""
    old = os.environ.get("XDG_CACHE_HOME")
    os.environ["XDG_CACHE_HOME"] = str(tmp_path_factory.mktemp("cache"))
    yield
    if old is None:
        del os.environ["XDG_CACHE_HOME"]
    else:
        os.environ["XDG_CACHE_HOME"] = old


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


# ---- compiling ---------------------------------------------------------------------------------


@pytest.mark.parametrize("target", ["atmega128", "cortex-m3"])
@pytest.mark.parametrize("name", BUNDLED)
def test_every_bundled_controller_builds_for_each_target_within_its_budget(tmp_path, name, target):
    fw = build_firmware(find_source(name), target, tmp_path / f"{name}.elf")
    part = targets()[target]
    assert fw.elf.is_file() and fw.text > 1000
    assert fw.flash_limit == part.flash and fw.ram_limit == part.ram
    assert fw.flash <= BUDGET[target]["flash"], f"{name} uses {fw.flash} bytes of flash"
    assert fw.ram <= BUDGET[target]["ram"], f"{name} uses {fw.ram} bytes of RAM"
    assert fw.warnings == []  # portable: no double, no heap, no printf
    assert (fw.hex is not None) == (target == "atmega128")


@pytest.mark.parametrize("target", ["atmega128", "cortex-m3"])
def test_the_local_transport_links_the_board_drivers(tmp_path, target):
    fw = build_firmware(find_source("walker"), target, tmp_path / "w.elf", transport="local")
    link = build_firmware(find_source("walker"), target, tmp_path / "l.elf", transport="link")
    assert fw.text > link.text  # the local peer of protocol v1 and the driver stubs


def test_compile_controller_writes_elf_and_hex_and_reports_sizes(tmp_path):
    out = tmp_path / "fw" / "learner.elf"
    r = run_cli("compile-controller", "learner", "--target", "atmega128", "-o", str(out), "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["target"] == "atmega128" and s["transport"] == "link" and s["elf"] == str(out)
    assert s["flash"]["used"] == s["text"] + s["data"] and s["flash"]["limit"] == 131072
    assert s["ram"]["used"] == s["data"] + s["bss"] and s["ram"]["limit"] == 4096
    assert 0 < s["ram"]["percent"] < 100
    hex_lines = Path(s["hex"]).read_text().split()
    assert all(line.startswith(":") for line in hex_lines) and hex_lines[-1] == ":00000001FF"
    human = run_cli("compile-controller", "car", "--target", "cortex-m3", "-o", str(tmp_path / "car.elf"))
    assert human.returncode == 0
    assert re.search(r"flash +\d+ of +131072 bytes", human.stdout)
    assert "bytes left for the stack" in human.stdout


def test_compile_controller_for_the_host_builds_the_process(tmp_path):
    r = run_cli("compile-controller", "idle", "--target", "host", "-o", str(tmp_path / "idle"), "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["flash"]["limit"] is None and s["text"] > 0
    assert os.access(tmp_path / "idle", os.X_OK)


def test_a_program_that_does_not_fit_fails_with_the_numbers(tmp_path):
    ram = write(
        tmp_path,
        "ram.c",
        '#include "ussr/ussr.h"\nstatic uint8_t buf[5000];\n'
        "int main(void) { ussr_init(); buf[ussr_module_id()] = 1; return buf[7]; }\n",
    )
    r = run_cli("compile-controller", str(ram), "--target", "atmega128", "-o", str(tmp_path / "ram.elf"))
    assert r.returncode == 3
    assert "does not fit the atmega128" in r.stderr and "RAM" in r.stderr and "of 4096 bytes" in r.stderr
    assert not (tmp_path / "ram.elf").exists()
    flash = write(
        tmp_path,
        "flash.c",
        '#include "ussr/ussr.h"\nstatic const uint8_t table[140000] = {1};\n'
        "int main(void) { ussr_init(); return table[ussr_module_id()]; }\n",
    )
    r = run_cli("compile-controller", str(flash), "--target", "cortex-m3", "-o", str(tmp_path / "flash.elf"))
    assert r.returncode == 3
    assert re.search(r"does not fit the cortex-m3: flash \d+ of 131072 bytes", r.stderr), r.stderr


def test_double_heap_and_missing_os_are_reported(tmp_path):
    src = write(
        tmp_path,
        "port.c",
        '#include <stdlib.h>\n#include "ussr/ussr.h"\n'
        "static float* volatile keep;\n"
        "int main(void) {\n"
        "  double gain = 0.5;\n"
        "  ussr_init();\n"
        "  keep = malloc(16);\n"
        "  keep[0] = (float)(gain * ussr_module_id());\n"
        "  for (;;) ussr_delay(1000);\n"
        "}\n",
    )
    avr = build_firmware(src, "atmega128", tmp_path / "a.elf")
    assert any("line 5" in w and "'double' is 32 bits" in w for w in avr.warnings), avr.warnings
    assert any("heap (malloc" in w for w in avr.warnings), avr.warnings
    arm = build_firmware(src, "cortex-m3", tmp_path / "b.elf")
    assert any("double-precision" in w and "__aeabi_dmul" in w for w in arm.warnings), arm.warnings
    # what an MCU without an operating system lacks: files
    files = write(
        tmp_path,
        "files.c",
        '#include <stdio.h>\n#include "ussr/ussr.h"\nint main(void) { ussr_init(); return fopen("x", "r") != 0; }\n',
    )
    r = run_cli("compile-controller", str(files), "--target", "atmega128", "-o", str(tmp_path / "f.elf"))
    assert r.returncode == 3 and "undefined reference to `fopen'" in r.stderr
    assert "no operating system" in r.stderr
    arm = build_firmware(files, "cortex-m3", tmp_path / "g.elf")
    assert any("system calls (_open" in w for w in arm.warnings), arm.warnings


def test_compile_errors_name_the_file_and_line(tmp_path):
    r = run_cli(
        "compile-controller",
        str(DATA / "controllers" / "broken.c"),
        "--target",
        "cortex-m3",
        "-o",
        str(tmp_path / "x.elf"),
    )
    assert r.returncode == 3 and "cannot compile" in r.stderr and re.search(r"broken\.c:\d+", r.stderr)
    r = run_cli("compile-controller", "nosuch", "--target", "atmega128")
    assert r.returncode == 3 and "not a bundled controller" in r.stderr and "learner" in r.stderr


def test_a_missing_cross_compiler_says_what_to_install(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(ussr.ControllerError, match="apt-get install gcc-avr"):
        build_firmware(find_source("idle"), "atmega128", tmp_path / "idle.elf")


# ---- firmware in the loop ------------------------------------------------------------------------


def probe_run(tmp_path, program: str, args: str = "", seconds: float = 1.1, stats=None):
    """Run fil_probe (host build or FIL) alone, with one radio packet sent at t = 10 ms."""
    xml = robot_xml(f'<module name="a" cell="0 0 0" controller="{program} {args}"/>')
    env = {"USSR_FIL_STATS": str(stats)} if stats else {}
    old = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    try:
        with ussr.Simulation(write(tmp_path, "probe.xml", xml), seed=1) as sim:
            sent = []
            sim.every(0.01, lambda s: sent or (s.broadcast(b"x"), sent.append(s.time)))
            sim.run(seconds)
            return [(round(e.time, 3), e.text) for e in sim.events]
    finally:
        for k, v in old.items():
            os.environ.pop(k) if v is None else os.environ.__setitem__(k, v)


def test_fil_turns_take_the_firmwares_mcu_time(tmp_path):
    host = probe_run(tmp_path, str(PROBE))
    fil = probe_run(tmp_path, f"fil:{PROBE}", stats=tmp_path)
    h, f = ({text: t for t, text in events if "module" not in text} for events in (host, fil))
    # the host build answers at once; the firmware spends 23 ms (368000 cycles at 16 MHz) between
    # "start" and "done", so "done" belongs to the 10 ms step it was sent in
    assert h["start"] == f["start"] == 0.0 and h["done"] == 0.0 and f["done"] == 0.020
    # the packet of t = 10 ms waits until the busy MCU reads its next TICK (at 30 ms)
    assert h["packet"] == 0.010 and f["packet"] == 0.030
    # delays count from the last TICK, alike in both
    assert [h[f"t={k}"] for k in (250, 500, 750, 1000)] == [f[f"t={k}"] for k in (250, 500, 750, 1000)]
    s = read_stats(tmp_path)[0]
    # 23 ms of MCU time span 3 steps of 10 ms
    assert s["overruns"] == 1 and s["max_turn_steps"] == 3 and s["max_turn_cycles"] > 23 * 16000
    assert 0 < s["stack_peak"] < 1000 and s["ram_free_min"] > 0


def test_fil_statistics_go_into_a_directory_made_for_them_or_say_why_not(tmp_path, capfd):
    probe_run(tmp_path, f"fil:{PROBE}", seconds=0.1, stats=tmp_path / "new")
    assert read_stats(tmp_path / "new")[0]["turns"] > 0
    (tmp_path / "file").write_text("")
    probe_run(tmp_path, f"fil:{PROBE}", seconds=0.1, stats=tmp_path / "file" / "sub")
    assert "ussr-fil: cannot write the statistics to" in capfd.readouterr().err


def test_fil_reports_the_firmwares_exit_status_and_stack_overflow(tmp_path, capfd):
    events = probe_run(tmp_path, f"fil:{PROBE}", "exit=7")
    assert any("exited with status 7" in text and "limp" in text for _, text in events), events
    events = probe_run(tmp_path, f"fil:{PROBE}", "deep=1", seconds=0.1)
    assert any("exited with status 4" in text for _, text in events), events
    assert "overflowed its stack" in capfd.readouterr().err


def test_fil_controllers_that_cannot_run_are_description_errors(tmp_path):
    write(tmp_path, "text.elf", "not firmware")
    for program, reason in [
        ("fil:nosuch", "not a bundled controller"),
        ("fil:gone.elf", "no such file"),
        ("fil:text.elf", "not an AVR ELF file"),
    ]:
        xml = robot_xml(f'<module name="a" cell="0 0 0" controller="{program}"/>')
        with pytest.raises(ussr.DescriptionError, match=reason) as e:
            ussr.Simulation(write(tmp_path, "bad.xml", xml))
        assert "bad.xml:1" in str(e.value) and "module 'a'" in str(e.value)


def test_the_local_transport_keeps_time_with_the_boards_timer(tmp_path):
    fw = build_firmware(PROBE, "atmega128", tmp_path / "probe.elf", transport="local")
    r = subprocess.run(
        [str(BRIDGE), "--standalone", "2000", str(fw.elf)], capture_output=True, text=True, timeout=60, check=False
    )
    assert r.returncode == 0, r.stderr
    lines = [line[len("ussr: ") :] for line in r.stderr.splitlines() if line.startswith("ussr: ")]
    # Timer1 at 1 kHz under simavr: each wait ends on its millisecond
    assert lines == ["start", "done", "t=250", "t=500", "t=750", "t=1000"]
    # and the CPU sleeps while it waits (also in the endless wait after t=1000)
    awake = float(re.search(r"awake ([\d.]+)%", r.stderr).group(1))
    assert awake < 10.0, r.stderr


def learning_run(fil: bool, robot: str, seconds: float, mode: str = "action"):
    spec = TrialSpec(experiment="fil", robot=robot, seed=3, minutes=seconds / 60.0, mode=mode)
    model = build_model(spec, firmware=fil)
    with ussr.Simulation(model, seed=spec.seed) as sim:
        sup = RewardSupervisor(sim, spec.period, spec.reward)
        sim.every(spec.period, sup)
        sim.run(seconds)
        assert not sim.faults
        logs = [(e.module, e.text) for e in sim.logs]
    return logs, [r for _, _, r in sup.records]


@pytest.mark.parametrize("mode, rows", [("action", 1), ("table", 5)])
def test_the_learners_firmware_learns_like_its_host_build(mode, rows):
    host_logs, host_rewards = learning_run(False, "two-wheeler", 22.0, mode)
    fil_logs, fil_rewards = learning_run(True, "two-wheeler", 22.0, mode)
    # per module, in the order each logged them (lines of different modules in one step may interleave)
    host_actions, fil_actions = (
        sorted(((m, re.search(r"it=(\d+) .*a=(\d)", t).groups()) for m, t in logs), key=lambda x: x[0])
        for logs in (host_logs, fil_logs)
    )
    # it=0..3 on each of the 3 modules, one line per table row
    assert len(host_rewards) == 3 and len(host_actions) == 3 * 4 * rows
    assert fil_actions == host_actions
    assert fil_rewards == pytest.approx(host_rewards, abs=1e-4)
