#!/usr/bin/env bash
# Installs what is missing, builds a preset and runs the whole test suite.
#   ./scripts/test.sh             # release
#   ./scripts/test.sh asan        # AddressSanitizer + UndefinedBehaviorSanitizer
#   ./scripts/test.sh tsan|debug  # any preset of CMakePresets.json
# TESSERA_ARCH=x86-64-v3 (or x86-64, x86-64-v4) builds for that level instead of this machine's CPU.
# TESSERA_WERROR=ON in the environment builds with warnings as errors (CI does).
# Extra arguments after the preset go to ctest (e.g. -R Png).
set -euo pipefail
cd "$(dirname "$0")/.."

preset="${1:-release}"
shift || true
./scripts/bootstrap.sh

echo "test: configuring preset $preset (TESSERA_WERROR=${TESSERA_WERROR:-OFF}, TESSERA_ARCH=${TESSERA_ARCH:-auto})"
# Always pass both, so an earlier run's values do not stick in the cache.
cmake --preset "$preset" -DTESSERA_WERROR="${TESSERA_WERROR:-OFF}" -DTESSERA_ARCH="${TESSERA_ARCH:-auto}"
echo "test: building preset $preset"
cmake --build --preset "$preset"
echo "test: running the tests of preset $preset"
ctest --preset "$preset" --output-on-failure -j2 "$@"
