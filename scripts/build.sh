#!/usr/bin/env bash
# Installs what is missing, builds the release preset (build/release) and
# renders the demo scene to out/demo.png.
#   ./scripts/build.sh            # release
#   ./scripts/build.sh debug      # any configure preset of CMakePresets.json
# TESSERA_ARCH=x86-64-v3 (or x86-64, x86-64-v4) builds for that level instead of this machine's CPU.
# TESSERA_WERROR=ON in the environment builds with warnings as errors.
set -euo pipefail
cd "$(dirname "$0")/.."

preset="${1:-release}"
./scripts/bootstrap.sh

echo "build: configuring preset $preset (TESSERA_WERROR=${TESSERA_WERROR:-OFF}, TESSERA_ARCH=${TESSERA_ARCH:-auto})"
# Always pass both, so an earlier run's values do not stick in the cache.
cmake --preset "$preset" -DTESSERA_WERROR="${TESSERA_WERROR:-OFF}" -DTESSERA_ARCH="${TESSERA_ARCH:-auto}"
echo "build: building preset $preset"
cmake --build --preset "$preset"

mkdir -p out
echo "build: rendering out/demo.png"
"build/$preset/tessera" render -o out/demo.png
echo "build: wrote out/demo.png"
