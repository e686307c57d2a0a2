#!/usr/bin/env bash
# Cross-build the contact-model plugin as a Windows DLL with Debian's mingw-w64 and check it:
# its export table holds PFC's four C entry points and hertzmorph's optional batch law (getBatchLaw,
# include/hertzmorph/batch_law.h), nothing else, and it imports no mingw runtime DLLs.
#
#   scripts/build-windows-dll.sh [build-dir]      (default build-mingw; -j from $JOBS, default nproc)
#
# Needs the Debian 12 packages g++-mingw-w64-x86-64 (with its binutils), cmake, make,
# libeigen3-dev and nlohmann-json3-dev. Output: <build-dir>/lib/contactmodelmechanical3dhertzmorph.dll
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-build-mingw}"
case "$BUILD" in /*) ;; *) BUILD="$ROOT/$BUILD" ;; esac
JOBS="${JOBS:-$(nproc)}"
TRIPLE=x86_64-w64-mingw32
DLL_NAME=contactmodelmechanical3dhertzmorph.dll
EXPORTS=(getName getMajorVersion getMinorVersion createInstance getBatchLaw)
RUNTIME_DLLS=(libstdc++-6.dll libgcc_s_seh-1.dll libwinpthread-1.dll)
EIGEN_DIR=/usr/include/eigen3
JSON_HEADER_DIR=/usr/include/nlohmann

fail() { echo "windows-dll: FAILED: $*" >&2; exit 1; }

for tool in cmake "$TRIPLE-g++-posix" "$TRIPLE-objdump"; do
  command -v "$tool" >/dev/null || fail "$tool not found (apt-get install cmake g++-mingw-w64-x86-64)"
done
[ -f "$EIGEN_DIR/Eigen/Core" ] || fail "$EIGEN_DIR/Eigen/Core missing (apt-get install libeigen3-dev)"
[ -f "$JSON_HEADER_DIR/json.hpp" ] || fail "$JSON_HEADER_DIR/json.hpp missing (apt-get install nlohmann-json3-dev)"

# nlohmann's headers sit directly in /usr/include, which must never be on the cross compiler's
# include path (glibc's headers): give it a build-local directory holding only a link to them.
mkdir -p "$BUILD/cross-include"
ln -sfn "$JSON_HEADER_DIR" "$BUILD/cross-include/nlohmann"

cmake -S "$ROOT" -B "$BUILD" \
  -DCMAKE_TOOLCHAIN_FILE="$ROOT/scripts/mingw-w64-x86_64.cmake" \
  -DCMAKE_BUILD_TYPE=Release \
  -DHERTZMORPH_PLUGIN_ONLY=ON \
  -DHERTZMORPH_EIGEN_INCLUDE_DIR="$EIGEN_DIR" \
  -DHERTZMORPH_JSON_INCLUDE_DIR="$BUILD/cross-include" \
  || fail "cmake configure"

# Build from scratch so that every warning is seen; the build must have none.
LOG="$BUILD/build.log"
cmake --build "$BUILD" --target contactmodelmechanical3dhertzmorph --clean-first -j "$JOBS" 2>&1 | tee "$LOG" \
  || fail "build (see $LOG)"
if grep -qi 'warning' "$LOG"; then
  grep -i 'warning' "$LOG" >&2
  fail "the cross build has warnings (see $LOG)"
fi

DLL="$BUILD/lib/$DLL_NAME"
[ -f "$DLL" ] || fail "$DLL was not produced"

HEADERS="$BUILD/objdump-p.txt"
"$TRIPLE-objdump" -p "$DLL" >"$HEADERS" || fail "objdump -p $DLL"
grep -q 'pei-x86-64' "$HEADERS" || fail "$DLL is not a PE32+ x86-64 image"

# The export name table: the lines after "[Ordinal/Name Pointer] Table" up to the first blank one,
# each like "	[   0] createInstance".
TABLE="$(awk '/\[Ordinal\/Name Pointer\] Table/ {on = 1; next} on && NF == 0 {exit} on' "$HEADERS")"
[ -n "$TABLE" ] || fail "$DLL has no export name table"
echo "windows-dll: export table of $DLL:"
echo "$TABLE"
mapfile -t NAMES < <(echo "$TABLE" | sed -E 's/^[[:space:]]*\[[[:space:]]*[0-9]+\][[:space:]]+//')
for want in "${EXPORTS[@]}"; do
  printf '%s\n' "${NAMES[@]}" | grep -qxF "$want" || fail "export $want missing from $DLL"
done
EXTRA=()
for name in "${NAMES[@]}"; do
  case " ${EXPORTS[*]} " in *" $name "*) ;; *) EXTRA+=("$name") ;; esac
done
[ "${#EXTRA[@]}" -eq 0 ] || fail "$DLL exports more than its five entry points: ${EXTRA[*]}"

IMPORTS="$(sed -n -E 's/^[[:space:]]*DLL Name: (.*)$/\1/p' "$HEADERS")"
echo "windows-dll: imported DLLs: $(tr '\n' ' ' <<<"$IMPORTS")"
BAD=()
for runtime in "${RUNTIME_DLLS[@]}"; do
  if printf '%s\n' "$IMPORTS" | grep -qixF "$runtime"; then BAD+=("$runtime"); fi
done
[ "${#BAD[@]}" -eq 0 ] ||
  fail "$DLL imports mingw runtime DLLs: ${BAD[*]} (link statically: -static-libgcc -static-libstdc++ -static)"

LIST="${EXPORTS[*]}"
echo "windows-dll: ${#EXPORTS[@]} exports ok (${LIST// /, })"
