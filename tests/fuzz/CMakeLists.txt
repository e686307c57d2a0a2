# libFuzzer targets (clang only): configure with
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DHERTZMORPH_FUZZ=ON \
#         -DHERTZMORPH_BUILD_TESTS=OFF -DHERTZMORPH_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   cmake --build build-fuzz --target fuzz_targets
# scripts/fuzz.sh does this and runs each target on a copy of its seed corpus (corpus/<target>/).
#
# The code under test is compiled here a second time, instrumented for coverage and with ASan and
# UBSan (the plugin's and harness_core's own targets stay uninstrumented): fuzz_model holds the
# plugin's sources, fuzz_harness_core mirrors harness_core's source list, so a file added there is
# fuzzed too. The fuzzers link the model directly (no dlopen), so its code is covered.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HERTZMORPH_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

# UBSan aborts on its first report, so libFuzzer sees every one as a crash.
set(HERTZMORPH_FUZZ_SANITIZERS address,undefined)
set(HERTZMORPH_FUZZ_COMMON_FLAGS -fno-omit-frame-pointer -fno-sanitize-recover=undefined)

# Absolute paths of a target's sources (they are relative to its own directory).
function(hertzmorph_fuzz_sources_of target out)
  get_target_property(sources ${target} SOURCES)
  get_target_property(dir ${target} SOURCE_DIR)
  set(result "")
  foreach(source ${sources})
    if(IS_ABSOLUTE "${source}")
      list(APPEND result "${source}")
    else()
      list(APPEND result "${dir}/${source}")
    endif()
  endforeach()
  set(${out} ${result} PARENT_SCOPE)
endfunction()

function(hertzmorph_fuzz_instrument target)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,${HERTZMORPH_FUZZ_SANITIZERS}
                         ${HERTZMORPH_FUZZ_COMMON_FLAGS})
endfunction()

# The contact model, as in the plugin (contactmodel/CMakeLists.txt).
hertzmorph_fuzz_sources_of(contactmodelmechanical3dhertzmorph model_sources)
add_library(fuzz_model STATIC ${model_sources})
target_include_directories(fuzz_model PUBLIC ${PROJECT_SOURCE_DIR}/contactmodel)
target_link_libraries(fuzz_model PUBLIC hertzmorph_physics nlohmann_json::nlohmann_json)
hertzmorph_fuzz_instrument(fuzz_model)

# The host's core, as harness_core (harness/CMakeLists.txt).
hertzmorph_fuzz_sources_of(harness_core harness_sources)
add_library(fuzz_harness_core STATIC ${harness_sources})
target_include_directories(fuzz_harness_core PUBLIC $<TARGET_PROPERTY:harness_core,INCLUDE_DIRECTORIES>)
target_compile_definitions(fuzz_harness_core PRIVATE $<TARGET_PROPERTY:harness_core,COMPILE_DEFINITIONS>)
target_link_libraries(fuzz_harness_core PUBLIC hertzmorph_physics fmt::fmt nlohmann_json::nlohmann_json
                      ${CMAKE_DL_LIBS})
add_dependencies(fuzz_harness_core hertzmorph_revision)  # generated/revision.h
hertzmorph_fuzz_instrument(fuzz_harness_core)

set(HERTZMORPH_FUZZ_TARGETS fuzz_plugin_properties fuzz_archive_restore fuzz_json_inputs fuzz_narrow_phase fuzz_number_parser)
foreach(name ${HERTZMORPH_FUZZ_TARGETS})
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,${HERTZMORPH_FUZZ_SANITIZERS} ${HERTZMORPH_FUZZ_COMMON_FLAGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${HERTZMORPH_FUZZ_SANITIZERS})
  target_compile_definitions(${name} PRIVATE HERTZMORPH_FUZZ_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()
target_link_libraries(fuzz_plugin_properties PRIVATE fuzz_model)
target_link_libraries(fuzz_archive_restore PRIVATE fuzz_model)
target_link_libraries(fuzz_json_inputs PRIVATE fuzz_harness_core fuzz_model)  # loader 7 restores model archives
target_link_libraries(fuzz_narrow_phase PRIVATE fuzz_harness_core)
# The command line's number parser (harness/cli/number.cpp, part of the harness executable).
target_sources(fuzz_number_parser PRIVATE ${PROJECT_SOURCE_DIR}/harness/cli/number.cpp)
target_include_directories(fuzz_number_parser PRIVATE ${PROJECT_SOURCE_DIR}/harness)
target_link_libraries(fuzz_number_parser PRIVATE hertzmorph_physics fmt::fmt)

add_custom_target(fuzz_targets DEPENDS ${HERTZMORPH_FUZZ_TARGETS})
