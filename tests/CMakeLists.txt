include(Catch)

add_library(test_main OBJECT test_main.cpp)
target_link_libraries(test_main PUBLIC Catch2::Catch2)

function(hertzmorph_test name)
  add_executable(${name} ${name}.cpp $<TARGET_OBJECTS:test_main>)
  target_link_libraries(${name} PRIVATE harness_core Catch2::Catch2)
  target_compile_definitions(${name} PRIVATE
    HERTZMORPH_TEST_PLUGIN_PATH="$<TARGET_FILE:contactmodelmechanical3dhertzmorph>")
  add_dependencies(${name} contactmodelmechanical3dhertzmorph)
  catch_discover_tests(${name} TEST_PREFIX "${name}.")
endfunction()

hertzmorph_test(test_ellipsoid)
hertzmorph_test(test_force_law)
hertzmorph_test(test_plugin)
hertzmorph_test(test_narrow_phase)
hertzmorph_test(test_twoparticle)

# The command line, end to end: the README's main command, exit codes, and the host not being
# linked against the plugin.
set(HARNESS $<TARGET_FILE:harness>)
add_test(NAME cli.twoparticle_P3_json_passes
  COMMAND sh -c "\"$0\" twoparticle --shape P3 --json | grep -q '\"passed\": true'" ${HARNESS})
add_test(NAME cli.unknown_shape_exits_2
  COMMAND sh -c "\"$0\" twoparticle --shape P9 2>&1; test $? -eq 2" ${HARNESS})
set_tests_properties(cli.unknown_shape_exits_2 PROPERTIES PASS_REGULAR_EXPRESSION "valid shapes are P1")
add_test(NAME cli.nan_omega_exits_2
  COMMAND sh -c "\"$0\" twoparticle --omega nan --sphericity 0.25 --de 0.0063 2>&1; test $? -eq 2" ${HARNESS})
set_tests_properties(cli.nan_omega_exits_2 PROPERTIES PASS_REGULAR_EXPRESSION "--omega = nan is not a finite number")
add_test(NAME cli.missing_material_exits_2
  COMMAND sh -c "\"$0\" twoparticle --material /nonexistent/material.json 2>&1; test $? -eq 2" ${HARNESS})
set_tests_properties(cli.missing_material_exits_2 PROPERTIES PASS_REGULAR_EXPRESSION "cannot open input file")
add_test(NAME cli.bad_plugin_path_exits_2
  COMMAND sh -c "\"$0\" --model /nonexistent/plugin.so plugin-info 2>&1; test $? -eq 2" ${HARNESS})
add_test(NAME cli.validate_twenty_cases_pass
  COMMAND sh -c "\"$0\" validate --no-plots --out \"$1\" | grep -q '20 cases.*all passed'" ${HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/validate_out)
add_test(NAME cli.plugin_info_lists_name
  COMMAND sh -c "\"$0\" plugin-info | grep -q 'contactmodelmechanical3dhertzmorph'" ${HARNESS})
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_test(NAME cli.harness_not_linked_to_plugin
    COMMAND sh -c "! ldd \"$0\" | grep -q contactmodelmechanical" ${HARNESS})
endif()
