# Tests of the railvib program run as a user runs it (exit codes, messages, output files).
railvib_add_test(cli_tests
  SOURCES cli_test.cpp
  LIBS railvib::common GTest::gmock
  LABELS unit)
target_compile_definitions(cli_tests PRIVATE RAILVIB_EXE="$<TARGET_FILE:railvib>")
add_dependencies(cli_tests railvib)
