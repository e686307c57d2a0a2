# The contact-model plugin: a MODULE library the host loads at run time, named like PFC's
# contact-model DLLs (no "lib" prefix): build/lib/contactmodelmechanical3dhertzmorph.so (.dll).
add_library(contactmodelmechanical3dhertzmorph MODULE hertzmorph_model.cpp hertzmorph_law.cpp plugin_exports.cpp)
set_target_properties(contactmodelmechanical3dhertzmorph PROPERTIES
  PREFIX ""
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(contactmodelmechanical3dhertzmorph PRIVATE HERTZMORPH_BUILDING_PLUGIN)
target_link_libraries(contactmodelmechanical3dhertzmorph PRIVATE hertzmorph_physics nlohmann_json::nlohmann_json)
# Every symbol the plugin needs must be resolved when it is linked, not when a host loads it.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND NOT HERTZMORPH_SANITIZE)
  target_link_options(contactmodelmechanical3dhertzmorph PRIVATE "LINKER:--no-undefined")
endif()

# The same model as a PFC contact-model plugin (source adapter, stand-in SDK headers): docs/pfc.md.
add_subdirectory(pfc)
