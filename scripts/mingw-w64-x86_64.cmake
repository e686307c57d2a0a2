# CMake toolchain file: cross-build for 64-bit Windows with Debian's mingw-w64
# (package g++-mingw-w64-x86-64). Used by scripts/build-windows-dll.sh:
#   cmake -S . -B build-mingw -DCMAKE_TOOLCHAIN_FILE=scripts/mingw-w64-x86_64.cmake -DHERTZMORPH_PLUGIN_ONLY=ON ...
#
# HERTZMORPH_MINGW_THREADS picks Debian's compiler variant: "posix" (default; winpthread, linked
# statically) or "win32" (native Win32 threads). The runtime (libgcc, libstdc++, winpthread) is
# linked statically so that the DLL imports no mingw DLLs (libgcc_s_seh-1.dll, libstdc++-6.dll,
# libwinpthread-1.dll), only Windows' own.

set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR x86_64)

set(HERTZMORPH_MINGW_TRIPLE x86_64-w64-mingw32)
if(NOT DEFINED HERTZMORPH_MINGW_THREADS)
  set(HERTZMORPH_MINGW_THREADS posix)
endif()
# Try-compiles re-read this file: pass the choice on to them.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES HERTZMORPH_MINGW_THREADS)

set(CMAKE_C_COMPILER ${HERTZMORPH_MINGW_TRIPLE}-gcc-${HERTZMORPH_MINGW_THREADS})
set(CMAKE_CXX_COMPILER ${HERTZMORPH_MINGW_TRIPLE}-g++-${HERTZMORPH_MINGW_THREADS})
set(CMAKE_RC_COMPILER ${HERTZMORPH_MINGW_TRIPLE}-windres)
set(CMAKE_AR ${HERTZMORPH_MINGW_TRIPLE}-ar CACHE FILEPATH "")
set(CMAKE_RANLIB ${HERTZMORPH_MINGW_TRIPLE}-ranlib CACHE FILEPATH "")

# Look for libraries, headers and packages only in the target root, never in the build machine's
# /usr (its headers are glibc's); programs come from the build machine.
set(CMAKE_FIND_ROOT_PATH /usr/${HERTZMORPH_MINGW_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# No mingw runtime DLLs: static libgcc and libstdc++, and -static for winpthread.
set(HERTZMORPH_MINGW_STATIC_RUNTIME "-static-libgcc -static-libstdc++ -static")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "${HERTZMORPH_MINGW_STATIC_RUNTIME}")
set(CMAKE_MODULE_LINKER_FLAGS_INIT "${HERTZMORPH_MINGW_STATIC_RUNTIME}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${HERTZMORPH_MINGW_STATIC_RUNTIME}")
