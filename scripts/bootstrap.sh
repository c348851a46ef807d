#!/usr/bin/env bash
# Installs the Debian packages tessera builds with, and only those missing:
# `apt-get update` runs only when something has to be installed. Safe to run
# again and again; works as root (CI: no stdin, CI=true) or through sudo.
set -euo pipefail

packages=(
  g++ cmake ninja-build pkg-config
  libpng-dev            # PNG reading and writing (docs/adr/0002-png-libpng.md)
  libjpeg62-turbo-dev   # JPEG reading (docs/adr/0005-jpeg-libjpeg-turbo.md)
  libcli11-dev          # the tessera program's command line (docs/adr/0003-cli11.md)
  libfmt-dev
  libtinygltf-dev       # glTF 2.0 parsing, compiled from its header (docs/adr/0007-scene-loaders.md)
  nlohmann-json3-dev    # tinygltf's JSON parser
  libtinyobjloader-dev  # OBJ/MTL parsing, compiled from its header
  libgtest-dev          # tests (docs/adr/0004-googletest-benchmark.md)
  libbenchmark-dev      # micro-benchmarks
  clang-format          # the format check in .ci/run
)

installed() {
  dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q '^install ok installed$'
}

missing=()
for package in "${packages[@]}"; do
  if installed "$package"; then
    echo "bootstrap: $package is installed"
  else
    echo "bootstrap: $package is missing"
    missing+=("$package")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "bootstrap: nothing to install"
  exit 0
fi

if ! command -v apt-get >/dev/null 2>&1; then
  echo "bootstrap: apt-get not found; install by hand: ${missing[*]}" >&2
  exit 1
fi
sudo=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo=(sudo)
  else
    echo "bootstrap: not root and no sudo; install by hand: ${missing[*]}" >&2
    exit 1
  fi
fi

export DEBIAN_FRONTEND=noninteractive
echo "bootstrap: apt-get update"
"${sudo[@]}" apt-get update -q </dev/null
echo "bootstrap: apt-get install ${missing[*]}"
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}" </dev/null
echo "bootstrap: done"
