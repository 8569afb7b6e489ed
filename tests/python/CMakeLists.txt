# The Python module's tests (pytest from Debian's python3-pytest), run by ctest with the module of
# the build tree on PYTHONPATH and the program as RAILVIB_EXE.
set(RAILVIB_PYTEST_ENV "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "RAILVIB_EXE=$<TARGET_FILE:railvib>"
    "OMP_NUM_THREADS=1")
# Case reading and editing, messages (seconds).
add_test(NAME python.case
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_case.py)
set_tests_properties(python.case PROPERTIES LABELS unit TIMEOUT 120 ENVIRONMENT "${RAILVIB_PYTEST_ENV}")
# The in-memory chain against the program, the Green's functions across speeds (about a minute).
add_test(NAME python.pipeline
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_pipeline.py)
set_tests_properties(python.pipeline PROPERTIES LABELS accuracy TIMEOUT 600 ENVIRONMENT "${RAILVIB_PYTEST_ENV}")
