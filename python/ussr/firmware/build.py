# SPDX-License-Identifier: MIT
"""Building a controller as firmware: the targets of ``targets.json``, cross-compilation against the
installed SDK and board layers, the size report against the part's limits, and portability checks.

The SDK with its board layer is compiled once per target, transport, compiler and source set into a
cached library (``$XDG_CACHE_HOME/ussr/firmware``); a controller is then one compile and one link.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import re
import shutil
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from ..toolchain import HOST_CFLAGS, SDK_DIR, host_compiler
from ..errors import ControllerError

CONTROLLER_SOURCES = SDK_DIR.parent / "controllers" / "src"
TRANSPORTS = ("link", "local")
STACK_HEADROOM = 512  # RAM below which a warning says the stack may not fit [bytes]
_HEAP = ("malloc", "calloc", "realloc", "free")
_PRINTF = ("vfprintf", "_vfprintf_r", "_svfprintf_r", "_vfiprintf_r")
_TO_DOUBLE = ("__aeabi_f2d", "__aeabi_i2d", "__aeabi_ui2d", "__aeabi_l2d", "__aeabi_ul2d")  # ARM EABI helpers
# newlib's system calls, which --specs=nosys.specs stubs out to fail (no operating system)
_SYSCALLS = (
    "_open",
    "_close",
    "_read",
    "_write",
    "_lseek",
    "_fstat",
    "_stat",
    "_isatty",
    "_link",
    "_unlink",
    "_kill",
    "_getpid",
    "_fork",
    "_execve",
    "_wait",
    "_times",
    "_gettimeofday",
)


@dataclass(frozen=True)
class Target:
    """One microcontroller target (an entry of targets.json)."""

    name: str
    summary: str
    tool_prefix: str
    debian: str
    cpu: tuple
    cflags: tuple  # common and target flags, CPU flags excluded
    ldflags: tuple  # common and target flags, with the linker script
    sources: tuple  # board sources, relative to the SDK
    flash: int  # [bytes]
    ram: int  # [bytes]
    clock_hz: int
    hex: bool
    warnings: tuple
    transports: dict = field(hash=False)

    def tool(self, name: str) -> str:
        """The path of one of the target's binutils (gcc, size, nm, objcopy)."""
        exe = self.tool_prefix + name
        path = shutil.which(exe)
        if path is None:
            raise ControllerError(
                f"{exe} is not installed, so nothing can be built for the {self.name} "
                f"(Debian: apt-get install {self.debian}; scripts/setup.sh installs it)"
            )
        return path


@functools.lru_cache(maxsize=None)
def targets() -> dict:
    """The microcontroller targets, by name."""
    path = SDK_DIR / "targets.json"
    if not path.is_file():
        raise ControllerError(f"the firmware SDK is not installed ({path} is missing); reinstall ussr")
    spec = json.loads(path.read_text())
    common = spec["common"]
    out = {}
    for name, t in spec["targets"].items():
        ldflags = [*common["ldflags"], *t["ldflags"]]
        if "linker_script" in t:
            ldflags += ["-T", str(SDK_DIR / t["linker_script"])]
        out[name] = Target(
            name=name,
            summary=t["summary"],
            tool_prefix=t["tool_prefix"],
            debian=t["debian"],
            cpu=tuple(t["cpu"]),
            cflags=tuple(common["cflags"] + t["cflags"]),
            ldflags=tuple(ldflags),
            sources=tuple(t["sources"]),
            flash=t["flash"],
            ram=t["ram"],
            clock_hz=t["clock_hz"],
            hex=t["hex"],
            warnings=tuple(common["warnings"]),
            transports=common["transports"],
        )
    return out


@dataclass
class Firmware:
    """A built controller: its files, sizes [bytes] and the part's limits (None on the host)."""

    source: Path
    target: str
    transport: str
    elf: Path
    hex: Optional[Path]
    text: int
    data: int
    bss: int
    flash_limit: Optional[int]
    ram_limit: Optional[int]
    warnings: list = field(default_factory=list)

    @property
    def flash(self) -> int:
        """Program memory: code and constants, plus the initial values of .data."""
        return self.text + self.data

    @property
    def ram(self) -> int:
        """Static RAM: .data and .bss (the stack comes on top)."""
        return self.data + self.bss

    def summary(self) -> dict:
        """Everything as plain data (the --json output)."""

        def use(used, limit):
            return {"used": used, "limit": limit, "percent": None if limit is None else round(100.0 * used / limit, 2)}

        return {
            "source": str(self.source),
            "target": self.target,
            "transport": self.transport,
            "elf": str(self.elf),
            "hex": None if self.hex is None else str(self.hex),
            "text": self.text,
            "data": self.data,
            "bss": self.bss,
            "flash": use(self.flash, self.flash_limit),
            "ram": use(self.ram, self.ram_limit),
            "warnings": list(self.warnings),
        }


def find_source(program: str, base_dir: str | os.PathLike = ".") -> Path:
    """A controller source: a bundled controller's by name (``learner``), else a path to a .c file."""
    if "/" not in program and not program.endswith(".c"):
        bundled = CONTROLLER_SOURCES / f"{program}.c"
        if bundled.is_file():
            return bundled
        known = ", ".join(sorted(p.stem for p in CONTROLLER_SOURCES.glob("*.c"))) or "none installed"
        raise ControllerError(
            f"'{program}' is not a bundled controller with firmware sources ({known}) and not a .c file"
        )
    path = Path(program)
    if not path.is_absolute():
        path = Path(base_dir) / path
    if not path.is_file():
        raise ControllerError(f"controller source {path}: no such file")
    return path


def _cache_root(cache: Optional[Path]) -> Path:
    if cache is not None:
        return Path(cache)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "ussr" / "firmware"


def _run(cmd: list) -> subprocess.CompletedProcess:
    return subprocess.run([str(c) for c in cmd], capture_output=True, text=True, check=False)


def _includes() -> list:
    return [f"-I{SDK_DIR / 'include'}", f"-I{SDK_DIR / 'src'}", f"-I{SDK_DIR / 'backends' / 'board'}"]


def _library_sources(t: Target, transport: str) -> list:
    sdk = sorted((SDK_DIR / "src").glob("*.c"))
    return sdk + [SDK_DIR / p for p in (*t.transports[transport], *t.sources)]


def _library_key(t: Target, transport: str, cc: str) -> str:
    """What the library depends on: the flags, the compiler and every source and header."""
    key = hashlib.sha256()
    key.update(" ".join([t.name, transport, *t.cpu, *t.cflags]).encode())
    key.update(_run([cc, "--version"]).stdout.encode())
    for p in sorted({*_library_sources(t, transport), *SDK_DIR.rglob("*.h")}):
        key.update(str(p.relative_to(SDK_DIR)).encode())
        key.update(p.read_bytes())
    return key.hexdigest()[:24]


def _library(t: Target, transport: str, cache: Path) -> Path:
    """The SDK and the board layer for a target and transport, compiled once and cached."""
    cc = t.tool("gcc")
    out_dir = cache / f"{t.name}-{transport}-{_library_key(t, transport, cc)}"
    lib = out_dir / "libussr_board.a"
    if lib.is_file():
        return lib
    cache.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(dir=cache, prefix=f".{t.name}-"))
    try:
        sources = _library_sources(t, transport)

        def compile_one(i_src):
            i, src = i_src
            obj = work / f"{i:02d}-{src.stem}.o"
            proc = _run([cc, *t.cpu, *t.cflags, *_includes(), "-c", src, "-o", obj])
            if proc.returncode != 0:
                raise ControllerError(f"cannot build the SDK for the {t.name} ({src.name}):\n{proc.stderr.strip()}")
            return obj

        with ThreadPoolExecutor(max_workers=min(4, os.cpu_count() or 1)) as pool:
            objects = list(pool.map(compile_one, enumerate(sources)))
        proc = _run([t.tool("ar"), "rcs", work / lib.name, *objects])
        if proc.returncode != 0:
            raise ControllerError(f"cannot archive the SDK for the {t.name}:\n{proc.stderr.strip()}")
        for obj in objects:
            obj.unlink()
        # publish the whole directory at once; a concurrent build that won keeps its own
        try:
            os.rename(work, out_dir)
        except OSError:
            if not lib.is_file():
                raise
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return lib


def _sizes(size_tool: str, elf: Path) -> tuple:
    proc = _run([size_tool, elf])
    m = re.search(r"^\s*(\d+)\s+(\d+)\s+(\d+)", proc.stdout.splitlines()[-1] if proc.stdout else "")
    if proc.returncode != 0 or not m:
        raise ControllerError(f"cannot read the sizes of {elf}: {proc.stderr.strip()}")
    return tuple(int(g) for g in m.groups())


def _symbols(nm: str, path: Path, undefined: bool = False) -> set:
    proc = _run([nm, *(["-u"] if undefined else []), path])
    return {line.split()[-1] for line in proc.stdout.splitlines() if line.strip()}


def _double_lines(cc: str, t: Target, source: Path) -> list:
    """Lines of the source itself (not its headers) that use the type double."""
    proc = _run([cc, *t.cpu, *t.cflags, *_includes(), "-E", source])
    lines, current, line_no = [], None, 0
    marker = re.compile(r'^# (\d+) "(.*)"')
    for text in proc.stdout.splitlines():
        m = marker.match(text)
        if m:
            line_no, current = int(m.group(1)), m.group(2)
            continue
        if current is not None and Path(current).resolve() == source.resolve():
            code = re.sub(r'"(\\.|[^"\\])*"|\'(\\.|[^\'\\])*\'', "", text)
            if re.search(r"\bdouble\b", code):
                lines.append(line_no)
        line_no += 1
    return lines


def _link_error(source: Path, t: Target, stderr: str) -> ControllerError:
    hint = ""
    if "undefined reference" in stderr:
        hint = (
            f"\n(the {t.name} has no operating system: a controller can use the SDK and the C library "
            f"of its toolchain, nothing else)"
        )
    return ControllerError(f"cannot link {source} for the {t.name}:\n{stderr.strip()}{hint}")


def _portability(t: Target, source: Path, cc: str, obj: Path, elf: Path, compiler_output: str) -> list:
    """Warnings about what the target lacks or does differently."""
    warnings = [line.strip() for line in compiler_output.splitlines() if "warning:" in line]
    nm = t.tool("nm")
    if t.tool_prefix == "avr-":
        lines = _double_lines(cc, t, source)
        if lines:
            where = ", ".join(str(n) for n in lines[:8]) + (" ..." if len(lines) > 8 else "")
            warnings.append(
                f"{source}: line {where}: 'double' is 32 bits on the {t.name} (avr-gcc), the "
                f"same as float: code that relies on 64-bit doubles loses precision and differs "
                f"from the host build"
            )
    else:
        called = _symbols(nm, obj, undefined=True)
        doubles = sorted(s for s in called if s.startswith("__aeabi_d") or s in _TO_DOUBLE)
        if doubles:
            warnings.append(
                f"{source}: uses double-precision arithmetic ({', '.join(doubles[:4])}), which "
                f"the {t.name} has no hardware for: it runs in software, many times slower than "
                f"float"
            )
    linked = _symbols(nm, elf)
    heap = [s for s in _HEAP if s in linked]
    if heap:
        warnings.append(
            f"{source}: uses the heap ({', '.join(heap)}): with {t.ram} bytes of RAM shared with "
            f"the stack an allocation can fail or fragment at run time; the SDK uses static "
            f"buffers only"
        )
    syscalls = [s for s in _SYSCALLS if s in linked]
    if syscalls:
        warnings.append(
            f"{source}: reaches the C library's system calls ({', '.join(syscalls[:4])}), which "
            f"the {t.name} lacks: with no operating system they always fail at run time"
        )
    if any(s in linked for s in _PRINTF):
        extra = " and avr-libc's default printf prints '?' for %f" if t.tool_prefix == "avr-" else ""
        warnings.append(
            f"{source}: uses printf-style formatting, which costs kilobytes of flash{extra}; "
            f"ussr_log_int and UssrText format without it"
        )
    return warnings


def _build_host(source: Path, out: Path) -> Firmware:
    lib = SDK_DIR / "lib" / "libussr_controller_host.a"
    if not lib.is_file():
        raise ControllerError(f"the controller SDK is not installed ({lib} is missing); reinstall ussr")
    cc = host_compiler()
    proc = _run(
        [cc, *HOST_CFLAGS, source, f"-I{SDK_DIR / 'include'}", f"-L{lib.parent}", "-lussr_controller_host", "-o", out]
    )
    if proc.returncode != 0:
        raise ControllerError(f"cannot compile {source} for the host:\n{proc.stderr.strip()}")
    size = shutil.which("size")
    text, data, bss = _sizes(size, out) if size else (0, 0, 0)
    warnings = [line.strip() for line in proc.stderr.splitlines() if "warning:" in line]
    return Firmware(source, "host", "socket", out, None, text, data, bss, None, None, warnings)


def build_firmware(
    source: str | os.PathLike,
    target: str = "atmega128",
    out: Optional[os.PathLike] = None,
    transport: str = "link",
    cache: Optional[os.PathLike] = None,
) -> Firmware:
    """Build a controller for a target ("host" or a key of targets()) and check that it fits.

    Args:
        source: the controller's .c file.
        target: "host", "atmega128" or "cortex-m3".
        out: the ELF (default ``<stem>.<target>.elf`` in the working directory); an Intel HEX goes
            beside it (same name, .hex) for targets that use one.
        transport: "link" (protocol v1 over the link UART: firmware in the loop, tethered runs) or
            "local" (the module runs alone; commands go to the board's drivers).
        cache: where the compiled SDK libraries are kept (default ``$XDG_CACHE_HOME/ussr/firmware``).

    Raises:
        ControllerError: no such source or toolchain, a compile or link error, or the program does
            not fit the part's flash or RAM.
    """
    source = Path(source)
    if not source.is_file():
        raise ControllerError(f"controller source {source}: no such file")
    known = targets()
    if target != "host" and target not in known:
        raise ValueError(f"unknown target '{target}' (known: host, {', '.join(known)})")
    if transport not in TRANSPORTS:
        raise ValueError(f"unknown transport '{transport}' (known: {', '.join(TRANSPORTS)})")
    out = Path(out) if out is not None else Path.cwd() / f"{source.stem}.{target}.elf"
    out.parent.mkdir(parents=True, exist_ok=True)
    if target == "host":
        return _build_host(source, out)
    t = known[target]
    lib = _library(t, transport, _cache_root(cache))
    cc = t.tool("gcc")
    with tempfile.TemporaryDirectory(dir=out.parent, prefix=f".{out.name}.") as tmp:
        obj, elf = Path(tmp) / "controller.o", Path(tmp) / out.name
        proc = _run([cc, *t.cpu, *t.cflags, *t.warnings, *_includes(), "-c", source, "-o", obj])
        if proc.returncode != 0:
            raise ControllerError(f"cannot compile {source} for the {t.name}:\n{proc.stderr.strip()}")
        compiler_output = proc.stderr
        link = [cc, *t.cpu, *t.ldflags, obj, lib, "-o", elf]
        proc = _run(link)
        if proc.returncode != 0:
            if not re.search(r"region|RAM overflow", proc.stderr):
                raise _link_error(source, t, proc.stderr)
            # a memory region overflowed: link regardless, for the numbers
            if _run([*link, "-Wl,--noinhibit-exec"]).returncode != 0 or not elf.is_file():
                raise _link_error(source, t, proc.stderr)
        text, data, bss = _sizes(t.tool("size"), elf)
        fw = Firmware(source, target, transport, out, None, text, data, bss, t.flash, t.ram)
        if proc.returncode != 0 or fw.flash > t.flash or fw.ram > t.ram:
            stack = "; the stack needs 1 KiB of it" if "RAM overflow" in proc.stderr else ""
            raise ControllerError(
                f"{source} does not fit the {t.name}: flash {fw.flash} of {t.flash} bytes, "
                f"RAM {fw.ram} of {t.ram} bytes (text {text}, data {data}, bss {bss})"
                f"{stack}"
            )
        fw.warnings = _portability(t, source, cc, obj, elf, compiler_output)
        if t.ram - fw.ram < STACK_HEADROOM:
            fw.warnings.append(
                f"{source}: static data leaves {t.ram - fw.ram} bytes of the {t.name}'s RAM "
                f"for the stack (the bundled learner's stack peaks near 500 bytes)"
            )
        os.replace(elf, out)
    if t.hex:
        fw.hex = out.with_suffix(".hex")
        proc = _run(
            [
                t.tool("objcopy"),
                "-O",
                "ihex",
                "-R",
                ".eeprom",
                "-R",
                ".fuse",
                "-R",
                ".lock",
                "-R",
                ".signature",
                out,
                fw.hex,
            ]
        )
        if proc.returncode != 0:
            raise ControllerError(f"cannot write {fw.hex}: {proc.stderr.strip()}")
    return fw


def cached_firmware(
    source: Path, target: str = "atmega128", transport: str = "link", cache: Optional[os.PathLike] = None
) -> Path:
    """The ELF of a controller for a target, built once per source and SDK library and cached."""
    root = _cache_root(cache)
    t = targets()[target]
    lib = _library(t, transport, root)
    key = hashlib.sha256(Path(source).read_bytes() + str(lib).encode()).hexdigest()[:24]
    elf = root / "elf" / key / f"{Path(source).stem}.{target}.elf"
    if not elf.is_file():
        with tempfile.TemporaryDirectory(dir=root, prefix=".elf-") as tmp:
            fw = build_firmware(source, target, Path(tmp) / elf.name, transport, root)
            elf.parent.mkdir(parents=True, exist_ok=True)
            os.replace(fw.elf, elf)
    return elf
