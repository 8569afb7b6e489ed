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

# `railvib simulate`: the whole chain into one run folder, and its failures.
railvib_add_test(simulate_tests
  SOURCES simulate_test.cpp
  LIBS railvib::common nlohmann_json::nlohmann_json GTest::gmock
  LABELS accuracy
  TIMEOUT 600)
target_compile_definitions(simulate_tests PRIVATE RAILVIB_EXE="$<TARGET_FILE:railvib>")
add_dependencies(simulate_tests railvib)

# `railvib simulate`'s folder (the chain in memory) against the stages run through files.
railvib_add_test(run_folder_tests
  SOURCES run_folder_test.cpp
  LIBS railvib::common nlohmann_json::nlohmann_json GTest::gmock
  LABELS accuracy
  TIMEOUT 600)
target_compile_definitions(run_folder_tests PRIVATE RAILVIB_EXE="$<TARGET_FILE:railvib>")
add_dependencies(run_folder_tests railvib)

# `railvib assess`: the metrics of a run folder, its outputs and its errors.
railvib_add_test(assess_cli_tests
  SOURCES assess_cli_test.cpp
  LIBS railvib::metrics railvib::common nlohmann_json::nlohmann_json GTest::gmock
  LABELS unit
  TIMEOUT 120)
target_compile_definitions(assess_cli_tests PRIVATE RAILVIB_EXE="$<TARGET_FILE:railvib>")
add_dependencies(assess_cli_tests railvib)

# The quick validation suite and its report (label suite: not in the default suite; .ci/run runs it).
railvib_add_test(validation_suite_tests
  SOURCES validation_suite_test.cpp
  LIBS railvib::common nlohmann_json::nlohmann_json GTest::gmock
  LABELS suite
  TIMEOUT 1200)
target_include_directories(validation_suite_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/report)
target_compile_definitions(validation_suite_tests PRIVATE RAILVIB_EXE="$<TARGET_FILE:railvib>")
add_dependencies(validation_suite_tests railvib)
