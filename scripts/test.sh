#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (CTest:
# unit tests, and MPI tests at 1, 2, 3 and 4 ranks). Extra arguments go to
# ctest, e.g. scripts/test.sh -R halo
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
# The ParaView test opens the output in ParaView itself, under Xvfb; the
# format test runs clang-format.
CUBEFSI_EXTRA_PACKAGES="paraview python3-paraview xvfb clang-format" "$CUBEFSI_ROOT/scripts/setup.sh"
cd "$CUBEFSI_BUILD"
ctest --output-on-failure -j "$(nproc)" "$@"
