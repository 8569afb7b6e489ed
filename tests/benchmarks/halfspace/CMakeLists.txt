# Timing of the layered-halfspace Green's functions: the three-layer site of the issue
# (64 receivers × 1024 frequencies), its scaling in receivers and frequencies, and the tram
# superposition of 100 sleeper loads. Run as described in docs/benchmarks.md.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Release")
  message(WARNING "railvib benchmarks are meant for Release builds (CMAKE_BUILD_TYPE is "
                  "'${CMAKE_BUILD_TYPE}'): timings from this build are not representative")
endif()
add_executable(halfspace_benchmark halfspace_benchmark.cpp)
target_link_libraries(halfspace_benchmark PRIVATE railvib::halfspace railvib::vehicle_track railvib::common
                      benchmark::benchmark)
target_compile_definitions(halfspace_benchmark PRIVATE RAILVIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
railvib_set_warnings(halfspace_benchmark)
