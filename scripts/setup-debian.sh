#!/usr/bin/env bash
# setup-debian.sh — installs every Debian 12 package peakseg's build, tests and benchmarks need.
# Idempotent and fast when everything is present (one dpkg-query, no apt-get). Run as root.
set -euo pipefail
pkgs=(
  gcc g++ make meson ninja-build pkg-config cmake          # toolchain (meson finds Embree 3 through cmake)
  libopenmesh-dev libembree-dev libopenimageio-dev          # mesh I/O, ray casting, PNG (render)
  libncurses-dev libvterm-dev libchafa-dev libglib2.0-dev   # terminal UI and its in-memory terminal
  libmetis-dev libsuitesparse-dev                           # over-segmentation, sparse solves
  clang libclang-rt-14-dev                                  # libFuzzer and sanitizer runtimes
  tmux xz-utils ca-certificates                             # real-terminal tests, PSB archives
  libcgal-dev                                               # bench/ only: the CGAL SDF comparison
)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#pkgs[@]} packages present"
  exit 0
fi
if [ "$(id -u)" != 0 ]; then
  echo "setup: missing packages (${missing[*]}); run this script as root" >&2
  exit 1
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
