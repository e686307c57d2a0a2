include(Catch)

add_library(test_main OBJECT test_main.cpp)
target_link_libraries(test_main PUBLIC Catch2::Catch2)

# A shared library that is not a contact-model plugin (no entry points), for the host's refusal test.
add_library(not_a_plugin MODULE not_a_plugin.cpp)
# The project's model behind a wrapper that records the host's lifecycle calls (test_lifecycle).
add_library(recording_plugin MODULE recording_plugin.cpp ${PROJECT_SOURCE_DIR}/contactmodel/hertzmorph_model.cpp)
set_target_properties(recording_plugin PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(recording_plugin PRIVATE HERTZMORPH_BUILDING_PLUGIN)
target_include_directories(recording_plugin PRIVATE ${PROJECT_SOURCE_DIR}/contactmodel)
target_link_libraries(recording_plugin PRIVATE hertzmorph_physics nlohmann_json::nlohmann_json)

function(hertzmorph_test name)
  add_executable(${name} ${name}.cpp $<TARGET_OBJECTS:test_main>)
  target_link_libraries(${name} PRIVATE harness_core Catch2::Catch2)
  target_compile_definitions(${name} PRIVATE
    HERTZMORPH_TEST_PLUGIN_PATH="$<TARGET_FILE:contactmodelmechanical3dhertzmorph>"
    HERTZMORPH_TEST_NOT_A_PLUGIN_PATH="$<TARGET_FILE:not_a_plugin>"
    HERTZMORPH_TEST_RECORDING_PLUGIN_PATH="$<TARGET_FILE:recording_plugin>")
  add_dependencies(${name} contactmodelmechanical3dhertzmorph not_a_plugin recording_plugin)
  catch_discover_tests(${name} TEST_PREFIX "${name}.")
endfunction()

hertzmorph_test(test_ellipsoid)
hertzmorph_test(test_force_law)
hertzmorph_test(test_plugin)
hertzmorph_test(test_narrow_phase)
hertzmorph_test(test_twoparticle)
hertzmorph_test(test_engine)
hertzmorph_test(test_broad_phase)
hertzmorph_test(test_vtu)
hertzmorph_test(test_clump)
hertzmorph_test(test_triaxial)
hertzmorph_test(test_hostile)
hertzmorph_test(test_fuzz_regressions)
hertzmorph_test(test_parallel)
hertzmorph_test(test_lifecycle)
target_link_libraries(test_lifecycle PRIVATE ${CMAKE_DL_LIBS})

# The command line, end to end: the README's main command, exit codes, and the host not being
# linked against the plugin.
set(HARNESS $<TARGET_FILE:harness>)
add_test(NAME cli.twoparticle_P3_json_passes
  COMMAND sh -c "\"$0\" twoparticle --shape P3 --json | grep -q '\"passed\": true'" ${HARNESS})
# Each checks the exit code and the message: expect_exit CODE PATTERN -- command...
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)
add_test(NAME cli.unknown_shape_exits_2
  COMMAND sh ${EXPECT} 2 "valid shapes are P1" ${HARNESS} twoparticle --shape P9)
add_test(NAME cli.nan_omega_exits_2
  COMMAND sh ${EXPECT} 2 "--omega = nan is not a finite number" ${HARNESS} twoparticle --omega nan --sphericity 0.25 --de 0.0063)
add_test(NAME cli.missing_material_exits_2
  COMMAND sh ${EXPECT} 2 "cannot open input file" ${HARNESS} twoparticle --material /nonexistent/material.json)
add_test(NAME cli.bad_plugin_path_exits_2
  COMMAND sh ${EXPECT} 2 "contact-model plugin not found" ${HARNESS} plugin-info --model /nonexistent/plugin.so)
add_test(NAME cli.out_of_range_de_exits_2
  COMMAND sh ${EXPECT} 2 "--de = 1e[+]300 is out of range" ${HARNESS} twoparticle --omega 0.5 --sphericity 0.25 --de 1e300)
add_test(NAME cli.shape_and_custom_exits_2
  COMMAND sh ${EXPECT} 2 "give one" ${HARNESS} twoparticle --shape P2 --omega 0.5 --sphericity 0.25 --de 0.0063)
add_test(NAME cli.validate_twenty_cases_pass
  COMMAND sh -c "\"$0\" validate --no-plots --out \"$1\" | grep -q '20 cases.*all passed'" ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/validate_out)
add_test(NAME cli.triaxial_unknown_sample_exits_2
  COMMAND sh ${EXPECT} 2 "valid samples are Shape1" ${HARNESS} triaxial --sample Shape9)
add_test(NAME cli.triaxial_strain_out_of_range_exits_2
  COMMAND sh ${EXPECT} 2 "--strain [(]final_axial_strain[)] = 0.9 is out of range" ${HARNESS} triaxial --strain 0.9)
add_test(NAME cli.triaxial_nan_inertial_number_exits_2
  COMMAND sh ${EXPECT} 2 "--inertial-number [(]loading_value[)] = nan" ${HARNESS} triaxial --inertial-number nan)
add_test(NAME cli.triaxial_resume_without_checkpoint_exits_2
  COMMAND sh ${EXPECT} 2 "checkpoint /nonexistent/checkpoint.hmc: cannot open it" ${HARNESS} triaxial --resume /nonexistent)
add_test(NAME cli.triaxial_custom_particle_needs_all_three_exits_2
  COMMAND sh ${EXPECT} 2 "needs all of --omega, --sphericity and --de" ${HARNESS} triaxial --omega 0.5)
# A tiny triaxial end to end, then the same split in two by --stop-at-step (exit 130) and --resume:
# short enough for the sanitizer stage, which skips the two long triaxial test cases.
set(TINY triaxial --particles 30 --strain 0.004 --max-stage-steps 2000 --no-plots --no-progress --checkpoint-interval 0)
add_test(NAME cli.triaxial_tiny_run_writes_summary
  COMMAND sh -c "d=\"$1\"; shift; rm -rf \"$d\" && \"$0\" \"$@\" --out \"$d\" && test -s \"$d/summary.json\" && test -s \"$d/vtu/triaxial.pvd\""
          ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/tiny_triaxial ${TINY})
add_test(NAME cli.triaxial_stop_and_resume
  COMMAND sh -c "d=\"$1\"; shift; rm -rf \"$d\"; \"$0\" \"$@\" --out \"$d\" --stop-at-step 3000; test $? -eq 130 && test -s \"$d/checkpoint.hmc\" && \"$0\" triaxial --resume \"$d\" --no-progress && test -s \"$d/summary.json\" && test ! -e \"$d/checkpoint.hmc\""
          ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/tiny_resume ${TINY})
# A mixed assembly (P1 and P5, two materials: data/mix_p1_p5_glass.json) end to end, and a mixed pair in collide.
add_test(NAME cli.triaxial_tiny_mixed_materials
  COMMAND sh -c "d=\"$1\"; shift; rm -rf \"$d\" && \"$0\" \"$@\" --out \"$d\" && grep -q '\"young_modulus\": 70000000000.0' \"$d/summary.json\""
          ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/tiny_mixed ${TINY} --mix ${PROJECT_SOURCE_DIR}/data/mix_p1_p5_glass.json)
add_test(NAME cli.collide_mixed_pair
  COMMAND sh -c "\"$0\" collide --a P5 --b P1 --material-a \"$1\" --json | tr -d ' \\n' | grep -q '\"material_a\":{\"density\":2500.0,\"friction\":0.5'"
          ${HARNESS} ${PROJECT_SOURCE_DIR}/data/material_glass.json)
add_test(NAME cli.bench_bed_zero_particles_exits_2
  COMMAND sh ${EXPECT} 2 "--particles = 0 is out of range" ${HARNESS} bench bed --particles 0)
add_test(NAME cli.bench_bed_nan_dt_exits_2
  COMMAND sh ${EXPECT} 2 "--dt = nan" ${HARNESS} bench bed --dt nan)
add_test(NAME cli.bench_suite_unknown_section_exits_2
  COMMAND sh ${EXPECT} 2 "section 'fast' is unknown" ${HARNESS} bench suite --sections fast --out ${CMAKE_CURRENT_BINARY_DIR}/bench_unknown)
# A tiny bed end to end: built into a fresh cache, timed on two threads, JSON fields present.
add_test(NAME cli.bench_bed_tiny_json
  COMMAND sh -c "d=\"$1\"; shift; rm -rf \"$d\" && \"$0\" bench bed --shape P1 --particles 40 --box 0.03 --steps 20 --threads 2 --json --cache \"$d\" > \"$d.json\" && grep -q '\"particle_steps_per_second\"' \"$d.json\" && grep -q '\"contacts_per_particle\"' \"$d.json\" && grep -q '\"built_now\": true' \"$d.json\""
          ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/bench_bed_cache)
add_test(NAME cli.plugin_info_lists_name
  COMMAND sh -c "\"$0\" plugin-info | grep -q 'contactmodelmechanical3dhertzmorph'" ${HARNESS})
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_test(NAME cli.harness_not_linked_to_plugin
    COMMAND sh -c "! ldd \"$0\" | grep -q contactmodelmechanical" ${HARNESS})
endif()

# The PFC adapter (contactmodel/pfc, built when Qt 5 Core is found) driven as PFC drives a
# contact-model DLL, through a fake PFC host, against the native plugin: docs/pfc.md.
if(TARGET contactmodelmechanical3dhertzmorph_pfc)
  add_executable(test_pfc_adapter pfc/test_pfc_adapter.cpp pfc/fake_pfc_host.cpp $<TARGET_OBJECTS:test_main>)
  target_include_directories(test_pfc_adapter PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/pfc)
  target_link_libraries(test_pfc_adapter PRIVATE harness_core pfc_sdk_standin Catch2::Catch2 ${CMAKE_DL_LIBS})
  target_compile_definitions(test_pfc_adapter PRIVATE
    HERTZMORPH_TEST_PLUGIN_PATH="$<TARGET_FILE:contactmodelmechanical3dhertzmorph>"
    HERTZMORPH_TEST_PFC_PLUGIN_PATH="$<TARGET_FILE:contactmodelmechanical3dhertzmorph_pfc>"
    HERTZMORPH_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  add_dependencies(test_pfc_adapter contactmodelmechanical3dhertzmorph contactmodelmechanical3dhertzmorph_pfc)
  catch_discover_tests(test_pfc_adapter TEST_PREFIX "test_pfc_adapter.")
endif()
