#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs every Debian package ntoa uses. Idempotent, non-interactive, run as root.
# Usage: scripts/setup.sh
set -euo pipefail

packages=(
  cmake g++ make ninja-build pkg-config   # Ninja: a target's sources compile while the libraries it links still build
  libeigen3-dev          # firmware: fixed-size matrices
  libcpputest-dev        # tests
  libbenchmark-dev       # bench
  liborocos-kdl-dev      # tests and bench only: the KDL peer
  libkdl-parser-dev      # tests: KDL chains read from URDF files (the built-in robots' reference)
  liburdfdom-dev         # the same tests, and ntoa-robot (the URDF importer)
  python3                # tools that generate docs from the code
  python3-matplotlib     # host_sim figures
  nlohmann-json3-dev     # host_sim scenario files and JSON reports
  libcli11-dev           # the host programs' command lines
  python3-canmatrix      # tests: a standard DBC decoder reads the candump logs
  can-utils              # vcan suite: candump, cansend, canplayer
  iproute2               # vcan suite: ip link (on a kernel with vcan)
  qemu-system-x86        # vcan suite on a kernel without CAN: boot Debian's kernel ...
  linux-image-amd64      # ... which ships can.ko, can-raw.ko, can-dev.ko, vcan.ko
  busybox-static         # ... with a busybox initramfs
  cpio                   # ... packed by cpio
  gcc-arm-none-eabi      # Cortex-M3/M4F/M7 images
  libnewlib-arm-none-eabi
  libstdc++-arm-none-eabi-newlib
  qemu-system-arm        # ... run on QEMU's mps2 boards
  g++-aarch64-linux-gnu  # aarch64 Linux build ...
  qemu-user              # ... whose test suite runs under qemu-aarch64
  libcpputest-dev:arm64  # ... with the target's CppUTest and KDL (multiarch, added below)
  liborocos-kdl-dev:arm64
  clang                  # fuzz preset: libFuzzer targets ...
  libclang-rt-14-dev     # ... with clang's fuzzer and sanitizer runtimes
  clang-tidy             # lint tests: static analysis of firmware/ and hal/
  clang-format           # lint.ClangFormat: the C++ layout (.clang-format)
  cppcheck
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages: ${missing[*]}; run this script as root" >&2
  exit 1
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
dpkg --print-foreign-architectures | grep -qx arm64 || dpkg --add-architecture arm64
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
