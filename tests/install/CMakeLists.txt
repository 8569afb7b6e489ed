# The install: `cmake --install` into a fresh prefix, a small project that finds railvib with
# find_package and links railvib::pipeline, the installed program and Python module (about 6 s).
add_test(NAME install.find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test -DPYTHON=${Python_EXECUTABLE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(install.find_package PROPERTIES LABELS accuracy TIMEOUT 600)
