#!/usr/bin/env bash
# The test command: installs what is missing, builds out of tree in build/, runs every ctest
# label (unit, verification, property, python, mpi, cases). Warnings are errors when CI is set.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tests/install_deps.sh
werror=OFF; [ -n "${CI:-}" ] && werror=ON
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DROCKDEM_WERROR=$werror >/dev/null
cmake --build build -j "$(nproc)"
cd build && ctest --output-on-failure -j "$(nproc)" "$@"
