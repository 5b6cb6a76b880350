#!/usr/bin/env bash
# Second command of the README: build (if needed) and run the whole test suite with ctest.
# Arguments go to ctest, e.g. ./run_tests.sh -L 'unit|mpi' or ./run_tests.sh -R e2e_help.
set -euo pipefail
cd "$(dirname "$0")"

missing=()
command -v cmake > /dev/null || missing+=(cmake)
command -v mpiexec > /dev/null || missing+=(mpiexec)
{ command -v pkg-config > /dev/null && pkg-config --exists PETSc; } || missing+=(PETSc)
if [ ${#missing[@]} -gt 0 ]; then
  echo "run_tests.sh: ${missing[*]} not found; run ./run.sh first (it installs the Debian" \
    "packages thinshell needs and builds it)" >&2
  exit 1
fi

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build -j"$(nproc)"
cd build
ctest --output-on-failure -j"$(nproc)" "$@"
