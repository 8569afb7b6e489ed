add_library(railvib_test_support INTERFACE)
add_library(railvib::test_support ALIAS railvib_test_support)
target_include_directories(railvib_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(railvib_test_support INTERFACE GTest::gtest)
target_compile_definitions(railvib_test_support INTERFACE
  RAILVIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(common)
add_subdirectory(vehicle_track)
add_subdirectory(halfspace)
add_subdirectory(cli)
if(RAILVIB_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
