# `cmake --install`: the program (bin/), the libraries and their headers with a CMake package
# config (lib/cmake/railvib/: find_package(railvib)), the Python module (lib/python3/dist-packages),
# the report generator (share/railvib/reports/, found by `railvib report` beside the program) and
# the docs (share/doc/railvib/). CPack makes a Debian package of the same (`cpack -G DEB` in the
# build folder).
include(CMakePackageConfigHelpers)
if(RAILVIB_ARCH STREQUAL "native")
  message(STATUS "railvib: RAILVIB_ARCH=native: an install or package of this build runs on this machine's "
                 "instruction set only; configure -DRAILVIB_ARCH=x86-64-v2 (or v3) for one meant for others")
endif()

set(RAILVIB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/railvib)
install(EXPORT railvibTargets NAMESPACE railvib:: DESTINATION ${RAILVIB_CMAKE_DIR} COMPONENT development)
configure_package_config_file(cmake/railvibConfig.cmake.in ${CMAKE_BINARY_DIR}/railvibConfig.cmake
                              INSTALL_DESTINATION ${RAILVIB_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/railvibConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/railvibConfig.cmake ${CMAKE_BINARY_DIR}/railvibConfigVersion.cmake
        DESTINATION ${RAILVIB_CMAKE_DIR} COMPONENT development)

install(TARGETS railvib RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT program)
install(DIRECTORY reports/ DESTINATION ${CMAKE_INSTALL_DATADIR}/railvib/reports COMPONENT program
        FILES_MATCHING PATTERN "*.py" PATTERN "*.md" PATTERN "__pycache__" EXCLUDE)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT program)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT program)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples COMPONENT program)
install(FILES datasets/brussels_t2000/case.toml datasets/brussels_t2000/PROVENANCE.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/railvib/datasets/brussels_t2000 COMPONENT program)

if(RAILVIB_BUILD_PYTHON)
  set(RAILVIB_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
      "Where `cmake --install` puts the Python package railvib (relative to the prefix)")
  install(TARGETS railvib_python LIBRARY DESTINATION ${RAILVIB_PYTHON_INSTALL_DIR}/railvib COMPONENT program)
  install(FILES python/railvib/__init__.py DESTINATION ${RAILVIB_PYTHON_INSTALL_DIR}/railvib COMPONENT program)
endif()

# The Debian package: the program, the module, the libraries and headers; its dependencies are
# the Debian packages of the run-time libraries (dpkg-shlibdeps) and the report's Python.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME railvib)
set(CPACK_PACKAGE_VENDOR "railvib")
set(CPACK_PACKAGE_CONTACT "railvib maintainers <railvib@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-numpy, python3-matplotlib")
# What a program built on the libraries needs besides (find_package(railvib)).
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "g++, cmake, pkg-config, libeigen3-dev, libfftw3-dev, libsundials-dev, libceres-dev, libsuitesparse-dev, libtomlplusplus-dev, nlohmann-json3-dev, libspdlog-dev, libfmt-dev")
include(CPack)
