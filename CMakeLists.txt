cmake_minimum_required(VERSION 3.25)
project(railvib VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Ground vibration from railway vehicles crossing track defects")

option(RAILVIB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RAILVIB_BUILD_BENCHMARKS "Build the Google Benchmark programs (Release only)" OFF)
option(RAILVIB_BUILD_PYTHON "Build the Python module railvib (pybind11)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The instruction set: by default the build machine's own (AVX2/AVX-512 and FMA where present),
# which the vectorised kernels (halfspace Bessel sums, FE element operator) need to run at
# speed; a portable level (x86-64-v2, x86-64-v3) for a binary that must run elsewhere, or
# "none" for the compiler's default (x86-64, SSE2). docs/benchmarks.md has the speed-ups.
set(RAILVIB_ARCH "native" CACHE STRING
    "-march= target: native (default), a level such as x86-64-v2 or x86-64-v3, or none")
if(NOT RAILVIB_ARCH STREQUAL "none")
  include(CheckCXXCompilerFlag)
  string(MAKE_C_IDENTIFIER "RAILVIB_MARCH_${RAILVIB_ARCH}" arch_check)
  check_cxx_compiler_flag("-march=${RAILVIB_ARCH}" ${arch_check})
  if(NOT ${arch_check})
    message(FATAL_ERROR "RAILVIB_ARCH=${RAILVIB_ARCH}: the compiler does not accept -march=${RAILVIB_ARCH}; "
                        "use native, a level such as x86-64-v2, or none")
  endif()
  add_compile_options(-march=${RAILVIB_ARCH})
  # Eigen's types cross into Debian's Ceres, built for generic x86-64: keep the static alignment
  # of fixed-size Eigen members at the library's 16 bytes, so that structs lay out alike (Eigen's
  # setting for binary compatibility; its vector code still uses the wider units). Eigen's heap
  # alignment still follows the instruction set: the one unit that frees matrices Ceres allocated
  # is built for generic x86-64 (identification/src/gradient_probe.hpp).
  add_compile_definitions(EIGEN_MAX_ALIGN_BYTES=16)
endif()
message(STATUS "railvib: instruction set RAILVIB_ARCH=${RAILVIB_ARCH}")

# The libraries are static and also linked into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(RailvibHelpers)
include(RailvibDependencies)

add_subdirectory(solvers/common)
add_subdirectory(solvers/vehicle_track)
add_subdirectory(solvers/halfspace)
add_subdirectory(solvers/soil)
add_subdirectory(identification)
add_subdirectory(validation)
add_subdirectory(pipeline)
add_subdirectory(validation/suite)
add_subdirectory(apps/railvib)
if(RAILVIB_BUILD_PYTHON)
  add_subdirectory(python)
endif()

include(RailvibInstall)

if(RAILVIB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
