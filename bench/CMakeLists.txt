# Google Benchmark programs. Added by the top-level CMakeLists.txt only when
# find_package(benchmark) succeeded.
#
# bench_force_law times one forceDisplacementLaw call of the hertzmorph plugin, loaded at run
# time through the host's PluginLibrary exactly as the harness loads it (never linked).
add_executable(bench_force_law bench_force_law.cpp)
target_link_libraries(bench_force_law PRIVATE harness_core benchmark::benchmark)
# Default plugin path (overridden at run time by $HERTZMORPH_MODEL).
target_compile_definitions(bench_force_law PRIVATE
  HERTZMORPH_BENCH_PLUGIN_PATH="$<TARGET_FILE:contactmodelmechanical3dhertzmorph>")
# The benchmark loads the plugin at run time; build it whenever the benchmark is built.
add_dependencies(bench_force_law contactmodelmechanical3dhertzmorph)

# bench_engine: narrow phase per pair; whole steps of dense packs (particle-steps per second).
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE harness_core benchmark::benchmark)
target_compile_definitions(bench_engine PRIVATE
  HERTZMORPH_BENCH_PLUGIN_PATH="$<TARGET_FILE:contactmodelmechanical3dhertzmorph>")
add_dependencies(bench_engine contactmodelmechanical3dhertzmorph)
