# Timing of the soil FE kernel (railvib::soil): the matrix-free hex8 operator beside an
# assembled CSR matrix of the same mesh, and a full central-difference step. Run as described
# in docs/benchmarks.md ("Soil FE kernel").
if(NOT CMAKE_BUILD_TYPE STREQUAL "Release")
  message(WARNING "railvib benchmarks are meant for Release builds (CMAKE_BUILD_TYPE is "
                  "'${CMAKE_BUILD_TYPE}'): timings from this build are not representative")
endif()
add_executable(soil_benchmark soil_benchmark.cpp)
target_link_libraries(soil_benchmark PRIVATE railvib::soil benchmark::benchmark OpenMP::OpenMP_CXX)
railvib_set_warnings(soil_benchmark)

# The axisymmetric model: one frequency and one time-domain run against the DOF count.
add_executable(axisymmetric_benchmark axisymmetric_benchmark.cpp)
target_link_libraries(axisymmetric_benchmark PRIVATE railvib::soil benchmark::benchmark)
railvib_set_warnings(axisymmetric_benchmark)
