cmake_minimum_required(VERSION 3.25)
project(railvib VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Ground vibration from railway vehicles crossing track defects")

option(RAILVIB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RAILVIB_BUILD_BENCHMARKS "Build the Google Benchmark programs (Release only)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(RailvibHelpers)
include(RailvibDependencies)

add_subdirectory(solvers/common)
add_subdirectory(solvers/vehicle_track)
add_subdirectory(solvers/halfspace)
add_subdirectory(solvers/soil)
add_subdirectory(identification)
add_subdirectory(validation)
add_subdirectory(apps/railvib)

if(RAILVIB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
