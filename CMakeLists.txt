cmake_minimum_required(VERSION 3.18)
project(hertzmorph VERSION 0.1.0 LANGUAGES CXX)

# Release unless the user asks otherwise.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HERTZMORPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HERTZMORPH_BUILD_TESTS "Build the Catch2 tests" ON)
option(HERTZMORPH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HERTZMORPH_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
# Only the plugin (contactmodel/ and hertzmorph_physics), e.g. for scripts/build-windows-dll.sh:
# no harness, tests, fuzzers or benchmarks, and no fmt, CLI11, Catch2 or OpenMP.
option(HERTZMORPH_PLUGIN_ONLY "Build only the contact-model plugin" OFF)

# Stable artefact paths that scripts rely on: build/bin/harness and
# build/lib/contactmodelmechanical3dhertzmorph.so
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
foreach(cfg ${CMAKE_CONFIGURATION_TYPES})
  string(TOUPPER ${cfg} CFG)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY_${CFG} ${CMAKE_BINARY_DIR}/bin)
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY_${CFG} ${CMAKE_BINARY_DIR}/lib)
endforeach()

if(MSVC)
  add_compile_options(/W4)
else()
  add_compile_options(-Wall -Wextra -Wpedantic)
  # The math library's errno is never read: sqrt and friends compile to single instructions.
  add_compile_options(-fno-math-errno)
endif()

if(HERTZMORPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(HERTZMORPH_PLUGIN_ONLY)
  # The plugin's two header-only libraries. A cross build cannot find_package the build machine's
  # (outside the target root): name the directory holding Eigen/ (/usr/include/eigen3) and the one
  # holding nlohmann/ -- never /usr/include itself (glibc's headers); build-windows-dll.sh links it.
  set(HERTZMORPH_EIGEN_INCLUDE_DIR "" CACHE PATH "Directory holding Eigen/Core (empty: find_package)")
  set(HERTZMORPH_JSON_INCLUDE_DIR "" CACHE PATH "Directory holding nlohmann/json.hpp (empty: find_package)")
  foreach(dep "EIGEN;Eigen3::Eigen;Eigen/Core" "JSON;nlohmann_json::nlohmann_json;nlohmann/json.hpp")
    list(GET dep 0 name)
    list(GET dep 1 target)
    list(GET dep 2 header)
    set(dir "${HERTZMORPH_${name}_INCLUDE_DIR}")
    if(dir)
      get_filename_component(real "${dir}" REALPATH)
      if(NOT EXISTS "${dir}/${header}" OR real MATCHES "^/usr(/local)?/include/?$")
        message(FATAL_ERROR "HERTZMORPH_${name}_INCLUDE_DIR=${dir}: needs ${header} and must not be /usr/include")
      endif()
      add_library(${target} INTERFACE IMPORTED)
      set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${dir}")
    endif()
  endforeach()
  if(NOT TARGET Eigen3::Eigen)
    find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  endif()
  if(NOT TARGET nlohmann_json::nlohmann_json)
    find_package(nlohmann_json 3.2 REQUIRED)
  endif()
else()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(fmt REQUIRED)
  find_package(nlohmann_json 3.2 REQUIRED)
  find_package(CLI11 REQUIRED)
  # Threads for contact detection and forces (SceneSettings::threads); without OpenMP the engine
  # runs serially with the same results.
  option(HERTZMORPH_OPENMP "Use OpenMP threads in the engine when the compiler has them" ON)
  if(HERTZMORPH_OPENMP)
    find_package(OpenMP COMPONENTS CXX)
  endif()
endif()

# Layer 1 and the shared plugin interface: header-only, pure functions.
add_library(hertzmorph_physics INTERFACE)
target_include_directories(hertzmorph_physics INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hertzmorph_physics INTERFACE Eigen3::Eigen)

add_subdirectory(contactmodel)
if(HERTZMORPH_PLUGIN_ONLY)
  return()  # nothing below: harness, tests, fuzzers, benchmarks
endif()
add_subdirectory(harness)

# The model inside LAMMPS (lammps/, build/bin/hertzmorph-lmp) when Debian's liblammps-dev and MPI
# are there. Debian's LAMMPSConfig.cmake stops the configure with an error when /usr/bin/lmp
# (package lammps) is missing, so it is only asked for when lmp is installed too.
option(HERTZMORPH_LAMMPS "Build the LAMMPS front end when Debian's liblammps is found" ON)
if(HERTZMORPH_LAMMPS)
  find_package(MPI QUIET COMPONENTS CXX)
  find_program(HERTZMORPH_LMP_PROGRAM lmp)
  if(MPI_CXX_FOUND AND HERTZMORPH_LMP_PROGRAM)
    find_package(LAMMPS QUIET)
  endif()
endif()
# The environment of every test (tests/, lammps/tests/): waiting OpenMP threads sleep instead of
# spinning. ctest -j runs tests side by side, and two tests of two or three threads each on two
# cores spun against each other: the thread-count tests took 30-40 s each instead of 1 s (the bits
# do not depend on the policy).
set(HERTZMORPH_TEST_ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

if(NOT HERTZMORPH_LAMMPS)
  message(STATUS "HERTZMORPH_LAMMPS is OFF: lammps/ (hertzmorph-lmp) is not built")
elseif(LAMMPS_FOUND AND MPI_CXX_FOUND)
  add_subdirectory(lammps)
else()
  message(STATUS "LAMMPS not found: lammps/ (hertzmorph-lmp) is not built (apt-get install liblammps-dev lammps openmpi-bin)")
endif()

# The Python module (python/, import hertzmorph) when pybind11 is found.
option(HERTZMORPH_PYTHON_MODULE "Build the Python module when pybind11 is found" ON)
if(HERTZMORPH_PYTHON_MODULE)
  add_subdirectory(python)
endif()

if(HERTZMORPH_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()

if(HERTZMORPH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(HERTZMORPH_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is not built")
  endif()
endif()
