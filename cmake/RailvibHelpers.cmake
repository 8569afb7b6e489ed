# Shared CMake functions of railvib: warnings per target and one function per test.

# railvib_set_warnings(<target>): the warning set every railvib target is built with.
function(railvib_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                         -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused
                         -Woverloaded-virtual -Wconversion -Wno-sign-conversion
                         -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  target_compile_features(${target} PUBLIC cxx_std_20)
  # GCC 12's AVX-512 intrinsics raise false (maybe-)uninitialized warnings inside Eigen's
  # reductions (GCC bug 105593, fixed in GCC 13) when the build targets an AVX-512 machine; a
  # RAILVIB_ARCH=none build keeps both warnings.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13
     AND NOT RAILVIB_ARCH STREQUAL "none")
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized)
  endif()
endfunction()

# railvib_add_library(<name> SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...]):
# target railvib_<name>, alias railvib::<name>, public headers in include/; installed with its
# headers and exported in railvibTargets (cmake/railvibConfig.cmake.in).
function(railvib_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(railvib_${name} STATIC ${ARG_SOURCES})
  add_library(railvib::${name} ALIAS railvib_${name})
  target_include_directories(railvib_${name}
                             PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(railvib_${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  railvib_set_warnings(railvib_${name})
  # A program built on the libraries must see Eigen's types as they do: the same instruction set
  # (Eigen's heap alignment follows it) and the same static alignment (CMakeLists.txt).
  if(NOT RAILVIB_ARCH STREQUAL "none")
    target_compile_options(railvib_${name} INTERFACE -march=${RAILVIB_ARCH})
    target_compile_definitions(railvib_${name} INTERFACE EIGEN_MAX_ALIGN_BYTES=16)
  endif()
  # `cmake --install`: the library as railvib::<name> of find_package(railvib), its headers.
  set_target_properties(railvib_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS railvib_${name} EXPORT railvibTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          COMPONENT development)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          COMPONENT development)
endfunction()

# railvib_add_test(<name> SOURCES ... LIBS ... LABELS ... [TIMEOUT s]):
# one GoogleTest executable registered with CTest under the given labels
# (unit: < 1 s each; accuracy: closed-form checks < 30 s; slow: opt-in).
# Each test runs single-threaded: ctest runs two at once on two cores, and OpenMP teams of two
# per test would oversubscribe them (busy-waiting threads slowed tests many times over).
function(railvib_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} railvib::test_support GTest::gtest_main)
  railvib_set_warnings(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
                       ENVIRONMENT OMP_NUM_THREADS=1
                       DISCOVERY_TIMEOUT 60)
endfunction()
