# hertzmorph-lmp: the model inside LAMMPS (Debian 12's liblammps-dev, OpenMPI). docs/lammps.md.
# The physics (include/hertzmorph), the model (contactmodel/hertzmorph_model.cpp, compiled in here
# instead of loaded with dlopen), the narrow phase and the rotation scheme (harness_core) are the
# project's own; nothing is copied.
add_executable(hertzmorph-lmp
  src/main.cpp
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
target_include_directories(hertzmorph-lmp PRIVATE src ${PROJECT_SOURCE_DIR}/contactmodel)
# LAMMPS's headers as SYSTEM headers (an imported target's include directories are): they do not
# build warning-free with -Wall -Wextra -Wpedantic.
target_link_libraries(hertzmorph-lmp PRIVATE LAMMPS::lammps MPI::MPI_CXX harness_core hertzmorph_physics
                      nlohmann_json::nlohmann_json)
# LAMMPS::post_create, defined in style_registry.cpp, in the executable's dynamic symbol table, so
# that the library's calls to it (its constructor, `clear`) reach it and the styles survive `clear`.
target_link_options(hertzmorph-lmp PRIVATE "LINKER:--export-dynamic-symbol=_ZN9LAMMPS_NS6LAMMPS11post_createEv")
target_link_libraries(hertzmorph-lmp PRIVATE ${CMAKE_DL_LIBS})

if(HERTZMORPH_BUILD_TESTS)
  enable_testing()  # this folder is added before the top level's enable_testing()
  add_subdirectory(tests)
endif()
