#!/usr/bin/env bash
# The sanitizer stage: a Debug build (-O1 so the engine tests stay within CI time) with
# AddressSanitizer and UndefinedBehaviorSanitizer, then the whole test suite. Any report fails
# the run (ASan aborts on an error; UBSan is built with -fno-sanitize-recover).
# Usage: scripts/test-sanitize.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build-asan}"
# The LAMMPS front end is left to the Release stage: its tests run under mpirun, whose OpenMPI
# allocations LeakSanitizer reports as leaks of ours; its contact kernel is the plugin's model,
# which the sanitizer stage covers through every other test.
# The Python module likewise: an instrumented extension cannot be imported into Debian's
# uninstrumented interpreter (the ASan runtime must come first); its C++ is the physics headers and
# the harness's two-particle theory, which the C++ tests cover here.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" -DHERTZMORPH_SANITIZE=ON \
  -DHERTZMORPH_BUILD_TESTS=ON -DHERTZMORPH_BUILD_BENCH=OFF -DHERTZMORPH_LAMMPS=OFF -DHERTZMORPH_PYTHON_MODULE=OFF
cmake --build "$build" -j"$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The four long triaxial runs (minutes under the sanitizers) are left to the Release stage; the
# same code runs here through cli.triaxial_tiny_run_writes_summary and cli.triaxial_stop_and_resume,
# the batch law through test_parallel and test_twoparticle, the periodic cell through test_periodic;
# the pebble culling's six 64-clump runs likewise (20 s in Release), its code through every clump test.
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" -E "small triaxial|resumed from a checkpoint|periodic triaxial|triaxial on the plugin|triaxial on the fast kernel|culled pebble pairs|skipping separated pairs"
