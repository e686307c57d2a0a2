# The hertzmorph contact model as a PFC contact-model plugin (docs/pfc.md), compiled here
# against the stand-in SDK headers of sdk_standin/ with Qt 5 Core. Two targets:
#   pfc_sdk_standin: the stand-in of Itasca's contactmodel library (the base classes' out-of-line
#                    part), a shared library as PFC's is, so that the plugin and a host share it;
#   contactmodelmechanical3dhertzmorph_pfc: the adapter + the native model, a MODULE library
#                    named like PFC's DLL (contactmodelmechanical3dhertzmorph007.so here).
find_package(Qt5 COMPONENTS Core QUIET)
if(NOT Qt5Core_FOUND)
  message(STATUS "Qt5 Core not found (Debian: qtbase5-dev): the PFC adapter (contactmodel/pfc) and its test are not built")
  return()
endif()

set(HERTZMORPH_PFC_STANDIN_DIR ${CMAKE_CURRENT_SOURCE_DIR}/sdk_standin)

add_library(pfc_sdk_standin SHARED sdk_standin/sdk_standin.cpp)
target_include_directories(pfc_sdk_standin PUBLIC ${HERTZMORPH_PFC_STANDIN_DIR})
target_compile_definitions(pfc_sdk_standin PRIVATE CONTACTMODEL_LIB PUBLIC DIM=3 QT_NO_KEYWORDS $<$<NOT:$<PLATFORM_ID:Windows>>:__LINUX>)
target_link_libraries(pfc_sdk_standin PUBLIC Qt5::Core)

# Sources of the DLL: the adapter, its exports, and the native model (the same file the native
# plugin is built from); not the native plugin_exports.cpp, whose entry points have the same names.
add_library(contactmodelmechanical3dhertzmorph_pfc MODULE
  contactmodelhertzmorph.cpp
  contactmodelhertzmorph_exports.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../hertzmorph_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../hertzmorph_law.cpp)
set_target_properties(contactmodelmechanical3dhertzmorph_pfc PROPERTIES
  PREFIX ""
  OUTPUT_NAME contactmodelmechanical3dhertzmorph007
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(contactmodelmechanical3dhertzmorph_pfc PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(contactmodelmechanical3dhertzmorph_pfc PRIVATE HERTZMORPH_LIB)
target_link_libraries(contactmodelmechanical3dhertzmorph_pfc PRIVATE
  pfc_sdk_standin hertzmorph_physics nlohmann_json::nlohmann_json)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND NOT HERTZMORPH_SANITIZE)
  target_link_options(contactmodelmechanical3dhertzmorph_pfc PRIVATE "LINKER:--no-undefined")
endif()
