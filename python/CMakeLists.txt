# The seqsync Python module (pybind11), for Debian's Python: /usr/bin/python3 is pinned because the
# python3 first on PATH may be another install without Debian's numpy, pytest and scikit-learn.
# Built into <build>/python/ (PYTHONPATH=<build>/python); installed into
# <prefix>/${SEQSYNC_PYTHON_INSTALL_DIR}.
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the seqsync module is built for")
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
set(SEQSYNC_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
  "Where `cmake --install` puts the Python module, relative to the prefix")

set(sources src/module.cpp src/data.cpp src/pipeline.cpp src/executor.cpp src/segment.cpp)
if(TARGET seqsync_eval)
  list(APPEND sources src/sim.cpp)
endif()
pybind11_add_module(seqsync_python ${sources})
set_target_properties(seqsync_python PROPERTIES OUTPUT_NAME seqsync LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(seqsync_python PRIVATE seqsync::execute seqsync::teach seqsync::segment nlohmann_json::nlohmann_json
  seqsync_warnings)
if(TARGET seqsync_eval)
  target_link_libraries(seqsync_python PRIVATE seqsync::eval)
  target_compile_definitions(seqsync_python PRIVATE SEQSYNC_PYTHON_WITH_SIM=1)
endif()

install(TARGETS seqsync_python LIBRARY DESTINATION ${SEQSYNC_PYTHON_INSTALL_DIR} COMPONENT python)

if(SEQSYNC_BUILD_TESTS)
  # The install rule: the installed module imports from the prefix alone.
  add_test(NAME PythonInstall.ModuleImportsFromPrefix
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_install_test.sh ${CMAKE_BINARY_DIR} ${SEQSYNC_PYTHON_INSTALL_DIR})
  set_tests_properties(PythonInstall.ModuleImportsFromPrefix PROPERTIES TIMEOUT 120)
  # The Python soak test (60 s, paced, nearly idle) runs here, beside the other tests, rather than
  # in scripts/test.sh's pytest run (which deselects the `soak` mark), so it costs CI no wall time.
  add_test(NAME Python.SoakTenThousandStepsPerSecond
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider -m soak ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_executor.py)
  set_tests_properties(Python.SoakTenThousandStepsPerSecond PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;SEQSYNC_PYTHON_DIR=${CMAKE_BINARY_DIR}/python;SEQSYNC_CLI=$<TARGET_FILE:seqsync>")
endif()
