# The Python module (app/python/): pytest with Debian's /usr/bin/python3 (python3-pytest, python3-numpy),
# the module from build/python, the command line beside it for the parity tests.
add_test(NAME python_module_tests
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${QUADSIM_SOURCE_DIR})
set_tests_properties(python_module_tests PROPERTIES LABELS python TIMEOUT 300
                     ENVIRONMENT "PYTHONPATH=${QUADSIM_PYTHON_DIR};QUADSIM_EXE=$<TARGET_FILE:quadsim>")
