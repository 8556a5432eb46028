# SPDX-License-Identifier: MIT
"""``ussr compile-controller``: build a controller for a target and report its size against the part."""

from __future__ import annotations

import argparse
import json
import sys

from .build import TRANSPORTS, build_firmware, find_source, targets


def add_compile_parser(sub) -> None:
    """Add the compile-controller subcommand to the ``ussr`` command group."""
    p = sub.add_parser(
        "compile-controller", help="build a controller as firmware (or for the host); report its flash and RAM"
    )
    p.add_argument("source", help="a controller .c file, or the name of a bundled controller (e.g. learner)")
    p.add_argument(
        "--target",
        default="atmega128",
        choices=["host", *targets()],
        help="atmega128 (ATRON, default), cortex-m3 (generic ARM, M-TRAN's stand-in) or host",
    )
    p.add_argument(
        "-o",
        "--output",
        default=None,
        help="the ELF to write (default: STEM.TARGET.elf here); the Intel HEX goes beside it",
    )
    p.add_argument(
        "--transport",
        default="link",
        choices=TRANSPORTS,
        help="link: protocol v1 over the link UART (firmware in the loop, tethered; default); "
        "local: the module alone, commands to its drivers (stubs until filled in)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(fn=run)


def _use(name: str, used: int, limit) -> str:
    if limit is None:
        return f"  {name:<5} {used:7d} bytes"
    return f"  {name:<5} {used:7d} of {limit:7d} bytes ({100.0 * used / limit:5.1f}%)"


def run(args: argparse.Namespace) -> int:
    fw = build_firmware(find_source(args.source), args.target, args.output, args.transport)
    if args.json:
        print(json.dumps(fw.summary()))
    else:
        files = str(fw.elf) + (f", {fw.hex}" if fw.hex else "")
        print(f"{fw.source} -> {files} ({fw.target}, {fw.transport} transport)")
        print(_use("flash", fw.flash, fw.flash_limit) + f"   text {fw.text} + data {fw.data}")
        ram = _use("RAM", fw.ram, fw.ram_limit) + f"   data {fw.data} + bss {fw.bss}"
        if fw.ram_limit is not None:
            ram += f"; {fw.ram_limit - fw.ram} bytes left for the stack"
        print(ram)
    for w in fw.warnings:
        print(f"ussr: warning: {w}", file=sys.stderr)
    return 0
