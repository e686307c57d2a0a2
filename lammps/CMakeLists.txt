# hertzmorph-lmp: the model inside LAMMPS (Debian 12's liblammps-dev, OpenMPI). docs/lammps.md.
# The physics (include/hertzmorph), the model (contactmodel/hertzmorph_model.cpp, compiled in here
# instead of loaded with dlopen), the fast kernel's contact step (hertzmorph_fast_kernel, the same as
# the harness's contact table), the narrow phase and the rotation scheme (harness_core) are the
# project's own; nothing is copied.
#
# The styles are compiled once (hertzmorph_lammps_styles) for two users: the executable, and
# libhertzmorph_lammps.so, which registers them into an instance a program made itself (Python).
add_library(hertzmorph_lammps_styles OBJECT
  src/style_registry.cpp
  src/contact_kernel.cpp
  src/pair_hertzmorph.cpp
  src/stock_styles.cpp
  src/insertion.cpp
  src/fix_hertzmorph_history.cpp
  src/fix_hertzmorph_nve.cpp
  src/fix_hertzmorph_wall.cpp
  src/compute_hertzmorph.cpp
  ${PROJECT_SOURCE_DIR}/contactmodel/hertzmorph_model.cpp
  ${PROJECT_SOURCE_DIR}/contactmodel/hertzmorph_law.cpp)
target_include_directories(hertzmorph_lammps_styles PUBLIC src ${PROJECT_SOURCE_DIR}/contactmodel)
# LAMMPS's headers as SYSTEM headers (an imported target's include directories are): they do not
# build warning-free with -Wall -Wextra -Wpedantic.
target_link_libraries(hertzmorph_lammps_styles PUBLIC LAMMPS::lammps MPI::MPI_CXX harness_core hertzmorph_fast_kernel hertzmorph_physics
                      nlohmann_json::nlohmann_json)

add_executable(hertzmorph-lmp src/main.cpp src/post_create_hook.cpp)
target_link_libraries(hertzmorph-lmp PRIVATE hertzmorph_lammps_styles ${CMAKE_DL_LIBS})
# LAMMPS::post_create, defined in post_create_hook.cpp, in the executable's dynamic symbol table, so
# that the library's calls to it (its constructor, `clear`) reach it and the styles survive `clear`.
target_link_options(hertzmorph-lmp PRIVATE "LINKER:--export-dynamic-symbol=_ZN9LAMMPS_NS6LAMMPS11post_createEv")

# For Python (lammps/python/hertzmorph_lammps.py, copied beside it): PYTHONPATH=build/lib.
add_library(hertzmorph_lammps MODULE src/python_module.cpp)
target_link_libraries(hertzmorph_lammps PRIVATE hertzmorph_lammps_styles)
set_target_properties(hertzmorph_lammps PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
configure_file(python/hertzmorph_lammps.py ${CMAKE_BINARY_DIR}/lib/hertzmorph_lammps.py COPYONLY)

if(HERTZMORPH_BUILD_TESTS)
  enable_testing()  # this folder is added before the top level's enable_testing()
  add_subdirectory(tests)
endif()
