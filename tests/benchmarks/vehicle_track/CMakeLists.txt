# Timing of the vehicle–track model: the paper case, its cost against the number of sleepers,
# and the track receptance. Run as described in docs/benchmarks.md.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Release")
  message(WARNING "railvib benchmarks are meant for Release builds (CMAKE_BUILD_TYPE is "
                  "'${CMAKE_BUILD_TYPE}'): timings from this build are not representative")
endif()
add_executable(vehicle_track_benchmark track_benchmark.cpp)
target_link_libraries(vehicle_track_benchmark PRIVATE railvib::vehicle_track benchmark::benchmark)
railvib_set_warnings(vehicle_track_benchmark)
