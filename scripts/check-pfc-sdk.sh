#!/bin/sh
# Compiles the PFC adapter (contactmodel/pfc/contactmodelhertzmorph.cpp and its exports) against
# a real Itasca PFC 7 plug-in SDK include tree, which is never part of this repository:
#
#   scripts/check-pfc-sdk.sh [PATH]        PATH, or else $HERTZMORPH_PFC_SDK: the SDK's include
#                                          tree (the folder holding contactmodel/, module/,
#                                          base/, shared/ ...; in an Itasca install the plug-in
#                                          files' "interface" folder)
#
# Without a path it says that it skipped and exits 0. With one it checks, and exits non-zero on
# the first failure:
#   1. GCC (-D__LINUX, -DDIM=3, -Wall -Wextra, the SDK as system headers): both files compile;
#   2. the adapter's object file instantiates no ArchiveStream operator& template (nm): nothing
#      is archived as raw bytes (a QString so archived would store its pointer);
#   3. with -DDIM=2 the compile stops at the adapter's own #error, with no other error;
#   4. clang++ targeting Windows (x86_64-w64-mingw32, -fms-extensions), where clang++ and the
#      mingw-w64 headers are installed: both files compile, and again no operator& template.
# Needs Qt 5 Core and Eigen 3 headers (pkg-config Qt5Core eigen3). HERTZMORPH_PFC_SDK_CXXFLAGS
# adds flags to every compile (e.g. -idirafter DIR for a header an incomplete copy lacks).
set -eu

sdk=${1:-${HERTZMORPH_PFC_SDK:-}}
if [ -z "$sdk" ]; then
  echo "check-pfc-sdk: SKIPPED: no PFC SDK include tree given (pass its path or set HERTZMORPH_PFC_SDK)"
  exit 0
fi
if [ ! -f "$sdk/contactmodel/src/contactmodelmechanical.h" ] || [ ! -f "$sdk/module/interface/dim.h" ]; then
  echo "check-pfc-sdk: '$sdk' is not a PFC SDK include tree (no contactmodel/src/contactmodelmechanical.h, module/interface/dim.h)" >&2
  exit 2
fi
sdk=$(cd "$sdk" && pwd)
repo=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/check-pfc-sdk.XXXXXX")
trap 'rm -rf "$work"' EXIT INT TERM

# The plug-in project's version.txt (the model's versions), with the SDK's major version.
major=$(sed -n 's/^#define MAJOR_VERSION[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$sdk/baseversion.txt" 2>/dev/null | head -n 1)
printf '#define MAJOR_VERSION %s\n#define UPDATE_VERSION 0\n' "${major:-7}" > "$work/version.txt"
# Some SDK headers include "dependencies/interface/...": the tree's place in Itasca's layout.
mkdir -p "$work/root/dependencies"
ln -s "$sdk" "$work/root/dependencies/interface"

qt=$(pkg-config --cflags Qt5Core)
eigen=$(pkg-config --cflags eigen3)
sources="contactmodelhertzmorph.cpp contactmodelhertzmorph_exports.cpp"
# fish/src/index.h includes "stdafx.h", which MSVC finds through its include stack and GCC
# does not: the SDK's (empty) base/src/stdafx.h, searched last.
flags="-std=c++17 -DHERTZMORPH_LIB -DQT_NO_KEYWORDS -isystem $sdk -isystem $work/root -idirafter $sdk/base/src -I$work
  -I$repo/include -I$repo/contactmodel -I$repo/contactmodel/pfc $eigen -Wall -Wextra
  ${HERTZMORPH_PFC_SDK_CXXFLAGS:-}"

no_raw_archive() {  # $1: nm, $2: object file
  if "$1" -C "$2" | grep -E 'operator&<' | grep -q 'ArchiveStream'; then
    echo "check-pfc-sdk: FAILED: $2 instantiates ArchiveStream's raw-bytes operator&:" >&2
    "$1" -C "$2" | grep -E 'operator&<' | grep 'ArchiveStream' >&2
    exit 1
  fi
  echo "check-pfc-sdk: $2: no ArchiveStream operator& template instantiated"
}

echo "check-pfc-sdk: SDK include tree $sdk (MAJOR_VERSION ${major:-unknown})"
for f in $sources; do
  # shellcheck disable=SC2086
  g++ $flags $qt -D__LINUX -DDIM=3 -fPIC -c "$repo/contactmodel/pfc/$f" -o "$work/gcc-${f%.cpp}.o"
done
echo "check-pfc-sdk: GCC $(g++ -dumpfullversion) -D__LINUX -DDIM=3: both files compile"
no_raw_archive nm "$work/gcc-contactmodelhertzmorph.o"

# shellcheck disable=SC2086
if g++ $flags $qt -D__LINUX -DDIM=2 -fPIC -c "$repo/contactmodel/pfc/contactmodelhertzmorph.cpp" \
  -o "$work/dim2.o" 2> "$work/dim2.log"; then
  echo "check-pfc-sdk: FAILED: the adapter compiled with DIM=2" >&2
  exit 1
fi
first=$(grep -m 1 -E ': (fatal )?error:' "$work/dim2.log" || true)
errors=$(grep -c -E ': (fatal )?error:' "$work/dim2.log" || true)
case "$first" in
  *"hertzmorph: the PFC adapter is for PFC3D only"*) ;;
  *) echo "check-pfc-sdk: FAILED: with DIM=2 the first error is not the adapter's own:" >&2
     cat "$work/dim2.log" >&2
     exit 1 ;;
esac
# The #error, then the fatal missing include that stops GCC there.
if [ "$errors" -gt 2 ]; then
  echo "check-pfc-sdk: FAILED: with DIM=2 there are $errors errors, not the adapter's alone:" >&2
  cat "$work/dim2.log" >&2
  exit 1
fi
echo "check-pfc-sdk: DIM=2 stops at the adapter's #error: $first"

mingw=$(ls -d /usr/lib/gcc/x86_64-w64-mingw32/*-posix 2>/dev/null | head -n 1 || true)
if command -v clang++ > /dev/null 2>&1 && [ -n "$mingw" ] && [ -d /usr/x86_64-w64-mingw32/include ]; then
  qtinc=$(pkg-config --variable=includedir Qt5Core)
  # Under _WIN32 the SDK includes MSVC's <codeanalysis\warnings.h> (its warning list for
  # `#pragma warning(disable: ...)`); mingw-w64 has none: an equivalent, searched last.
  mkdir -p "$work/msvc/codeanalysis"
  printf '#pragma once\n#define ALL_CODE_ANALYSIS_WARNINGS 26400\n' > "$work/msvc/codeanalysis/warnings.h"
  cp "$work/msvc/codeanalysis/warnings.h" "$work/msvc/codeanalysis\\warnings.h"
  # mingw-w64's <new> declares placement new itself (MSVC's marks that with these macros), and
  # utility/src/lowest.h checks the MSVC version unless _MSC_FULL_VER is its expected value.
  for f in $sources; do
    # Qt's Linux headers serve for the declarations (the Windows DLL links PFC's own Qt).
    # shellcheck disable=SC2086
    clang++ --target=x86_64-w64-mingw32 -fms-extensions $flags -Wno-unknown-pragmas -Wno-ignored-attributes \
      -isystem "$mingw/include/c++" -isystem "$mingw/include/c++/x86_64-w64-mingw32" \
      -isystem "$mingw/include/c++/backward" -isystem "$qtinc" -isystem "$qtinc/QtCore" -idirafter "$work/msvc" -D__PLACEMENT_NEW_INLINE -D__PLACEMENT_VEC_NEW_INLINE -D_MSC_FULL_VER=160040219 -DDIM=3 \
      -c "$repo/contactmodel/pfc/$f" -o "$work/win-${f%.cpp}.o"
  done
  echo "check-pfc-sdk: $(clang++ --version | head -n 1), --target=x86_64-w64-mingw32 -fms-extensions: both files compile"
  nm_win="nm"
  command -v llvm-nm > /dev/null 2>&1 && nm_win=llvm-nm
  no_raw_archive "$nm_win" "$work/win-contactmodelhertzmorph.o"
else
  echo "check-pfc-sdk: clang++ targeting Windows skipped (needs clang++ and the mingw-w64 headers)"
fi
echo "check-pfc-sdk: OK"
