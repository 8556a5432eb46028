#!/bin/sh
# SPDX-License-Identifier: MIT
# Install what is missing on Debian 12 (build tools, ODE, Eigen, pugixml, libpng, doctest, and for controller
# firmware the AVR and ARM cross-compilers and simavr), then a virtual environment in .venv with ussr
# and its test extras. Safe to run again.
set -eu
cd "$(dirname "$0")/.."

PKGS="g++ cmake ninja-build pkg-config libode-dev libeigen3-dev libpugixml-dev libpng-dev libtomlplusplus-dev doctest-dev python3-dev python3-venv gcc-avr binutils-avr avr-libc gcc-arm-none-eabi binutils-arm-none-eabi libnewlib-arm-none-eabi libsimavr-dev libelf-dev chromium ffmpeg libjs-three"
missing=""
for p in $PKGS; do
  dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"
done
if [ -n "$missing" ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO=sudo
  echo "setup: installing$missing"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends $missing
fi

[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q ".[test,lint]"
echo "setup: ussr installed in .venv"
