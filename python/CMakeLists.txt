# The Python module `hertzmorph` (pybind11, Debian's pybind11-dev), built for Debian's interpreter,
# /usr/bin/python3 (with python3-dev and python3-numpy): a python3 earlier on PATH (a pyenv shim)
# may lack Debian's numpy. Importable from the build tree: PYTHONPATH=build/python (docs/python.md).
set(HERTZMORPH_PYTHON /usr/bin/python3 CACHE FILEPATH "the interpreter the Python module is built for")
set(PYTHON_EXECUTABLE ${HERTZMORPH_PYTHON})  # pybind11's FindPythonLibsNew reads it
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: python/ (import hertzmorph) is not built (apt-get install pybind11-dev python3-dev python3-numpy)")
  return()
endif()
# With the command line's number parser (harness/cli/number.cpp) and its triaxial options
# (cli/triaxial_options.cpp, cli/common.cpp), parts of the harness executable: the numbers inside
# an option's text are read by one parser, and a triaxial run is configured by one conversion with
# one set of defaults.
pybind11_add_module(_hertzmorph src/module.cpp src/law.cpp src/experiments.cpp src/triaxial.cpp src/scene.cpp
  ${PROJECT_SOURCE_DIR}/harness/cli/number.cpp ${PROJECT_SOURCE_DIR}/harness/cli/triaxial_options.cpp
  ${PROJECT_SOURCE_DIR}/harness/cli/common.cpp)
target_link_libraries(_hertzmorph PRIVATE harness_core hertzmorph_physics CLI11::CLI11)
set_target_properties(_hertzmorph PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/hertzmorph)
configure_file(hertzmorph/__init__.py ${CMAKE_BINARY_DIR}/python/hertzmorph/__init__.py COPYONLY)
install(TARGETS _hertzmorph LIBRARY DESTINATION python/hertzmorph)
install(FILES hertzmorph/__init__.py DESTINATION python/hertzmorph)

if(HERTZMORPH_BUILD_TESTS)
  enable_testing()  # this folder is added before the top level's enable_testing()
  execute_process(COMMAND ${HERTZMORPH_PYTHON} -c "import pytest, numpy" RESULT_VARIABLE hertzmorph_no_pytest
                  OUTPUT_QUIET ERROR_QUIET)
  if(hertzmorph_no_pytest EQUAL 0)
    foreach(part law experiments triaxial scene campaign)
      add_test(NAME python_${part}
               COMMAND ${HERTZMORPH_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${part}.py)
      set_tests_properties(python_${part} PROPERTIES TIMEOUT 300
                           ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;HERTZMORPH_HARNESS=$<TARGET_FILE:harness>;${HERTZMORPH_TEST_ENVIRONMENT}")
    endforeach()
    # The examples run, small (python/examples: the Figs 3-6 figure, a sweep of M at 150 bodies to
    # 0.5 % strain, the oedometer at 40 bodies to 100 kPa): each exits 0 and writes its figure.
    add_test(NAME python_example_figs3_6
             COMMAND ${HERTZMORPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/examples/figs3_6.py ${CMAKE_CURRENT_BINARY_DIR}/figs3_6.png)
    add_test(NAME python_example_sweep_m
             COMMAND sh -c "rm -rf \"$2\" && exec \"$0\" \"$1\" --omegas 1,0.5 --particles 150 --strain 0.005 --threads 1 --out \"$2\""
                     ${HERTZMORPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/examples/sweep_m.py ${CMAKE_CURRENT_BINARY_DIR}/sweep_m)
    add_test(NAME python_example_oedometer
             COMMAND ${HERTZMORPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/examples/oedometer.py --particles 40 --stress 1e5 --speed 0.05
                     --out ${CMAKE_CURRENT_BINARY_DIR}/oedometer)
    set_tests_properties(python_example_figs3_6 python_example_sweep_m python_example_oedometer PROPERTIES TIMEOUT 300
                         ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;${HERTZMORPH_TEST_ENVIRONMENT}")
  else()
    message(STATUS "${HERTZMORPH_PYTHON} cannot import pytest and numpy: the python tests are not added (apt-get install python3-pytest python3-numpy)")
  endif()
endif()
