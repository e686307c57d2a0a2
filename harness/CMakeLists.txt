configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.h @ONLY)
# The git revision, looked up at every build (revision/revision.cmake rewrites the header only when
# it changed).
add_custom_target(hertzmorph_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/revision.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/revision/revision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/revision.h
  COMMENT "hertzmorph: source revision"
  VERBATIM)

# The fast kernel's step of one contact (kernel/fast_contact.h), linked by both hosts: harness_core's
# contact table and the LAMMPS front end (lammps/CMakeLists.txt).
add_library(hertzmorph_fast_kernel STATIC kernel/fast_contact.cpp)
target_include_directories(hertzmorph_fast_kernel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hertzmorph_fast_kernel PUBLIC hertzmorph_physics)

# The host machinery and experiments as a static library, so tests can drive them directly.
# It is NOT linked against the plugin: the plugin is loaded at run time with dlopen.
add_library(harness_core STATIC
  host/plugin_library.cpp
  host/checked_model.cpp
  geometry/ellipsoid_contact.cpp
  io/atomic_file.cpp
  export/vtu.cpp
  io/inputs.cpp
  material/material_json.cpp
  experiments/twoparticle.cpp
  experiments/validate.cpp
  experiments/collide.cpp
  experiments/lattice_pack.cpp
  engine/bodies.cpp
  engine/broad_phase.cpp
  geometry/clump.cpp
  engine/integrator.cpp
  engine/periodic_cell.cpp
  engine/walls.cpp
  engine/batch_store.cpp
  engine/contact_table.cpp
  engine/fast_kernel.cpp
  engine/scene.cpp
  engine/scene_accumulate.cpp
  engine/scene_detect.cpp
  engine/scene_threads.cpp
  engine/scene_clumps.cpp
  engine/timestep.cpp
  engine/scene_state.cpp
  analysis/micromechanics.cpp
  analysis/porosity.cpp
  analysis/critical_state.cpp
  experiments/random_pack.cpp
  experiments/triaxial.cpp
  experiments/triaxial_config.cpp
  experiments/triaxial_history.cpp
  experiments/triaxial_state.cpp
  experiments/triaxial_run.cpp
  experiments/triaxial_output.cpp
  experiments/campaign.cpp
  io/checkpoint.cpp
  io/progress.cpp
  io/plot_script.cpp
  experiments/bed.cpp
  export/lammps_data.cpp
  experiments/bench_suite.cpp
  geometry/pair_samples.cpp)
target_include_directories(harness_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(harness_core hertzmorph_revision)
target_compile_definitions(harness_core PRIVATE HERTZMORPH_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                           HERTZMORPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(harness_core PUBLIC hertzmorph_physics hertzmorph_fast_kernel fmt::fmt nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
if(OpenMP_CXX_FOUND)
  target_link_libraries(harness_core PUBLIC OpenMP::OpenMP_CXX)
endif()

add_executable(harness main.cpp cli/common.cpp cli/number.cpp cli/plugin_info_command.cpp cli/twoparticle_command.cpp cli/collide_command.cpp
  cli/triaxial_command.cpp cli/triaxial_options.cpp cli/bench_command.cpp)
add_dependencies(harness hertzmorph_revision)
target_compile_definitions(harness PRIVATE HERTZMORPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(harness PRIVATE harness_core CLI11::CLI11)
# The harness loads the plugin at run time; build it whenever the harness is built.
add_dependencies(harness contactmodelmechanical3dhertzmorph)
