# Tests of the railvib program run as a user runs it (exit codes, messages, output files).
railvib_add_test(cli_tests
  SOURCES cli_test.cpp
  LIBS railvib::common GTest::gmock
  LABELS unit)
target_compile_definitions(cli_tests PRIVATE RAILVIB_EXE="$<TARGET_FILE:railvib>")
add_dependencies(cli_tests railvib)

# The tram pipeline (track, halfspace, FE soil) run as a user runs it, the two soil methods
# compared.
railvib_add_test(tram_pipeline_tests
  SOURCES tram_pipeline_test.cpp
  LIBS railvib::common GTest::gmock
  LABELS accuracy
  TIMEOUT 600)
target_compile_definitions(tram_pipeline_tests PRIVATE RAILVIB_EXE="$<TARGET_FILE:railvib>")
add_dependencies(tram_pipeline_tests railvib)

# The site calibration (synthesize, calibrate track and soil) run as a user runs it.
railvib_add_test(calibration_pipeline_tests
  SOURCES calibration_pipeline_test.cpp
  LIBS railvib::common nlohmann_json::nlohmann_json GTest::gmock
  LABELS accuracy
  TIMEOUT 900)
target_compile_definitions(calibration_pipeline_tests PRIVATE RAILVIB_EXE="$<TARGET_FILE:railvib>")
add_dependencies(calibration_pipeline_tests railvib)
