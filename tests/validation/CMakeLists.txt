# The validation studies of the paper (validation/), run as accuracy tests.
railvib_add_test(validation_accuracy_tests
  SOURCES domain_size_study_test.cpp
  LIBS railvib::validation railvib::soil railvib::common nlohmann_json::nlohmann_json
  LABELS accuracy
  TIMEOUT 900)

# The absorbing border against the angle of incidence (the paper's Fig. 2): analytic and FE.
railvib_add_test(lysmer_absorption_tests
  SOURCES lysmer_absorption_test.cpp
  LIBS railvib::validation railvib::common nlohmann_json::nlohmann_json
  LABELS accuracy
  TIMEOUT 300)

# The suite's runner in-process: one quick case (domain-size, about 7 s) and a refused case file.
railvib_add_test(validation_suite_runner_tests
  SOURCES suite_test.cpp
  LIBS railvib::validation_suite railvib::common nlohmann_json::nlohmann_json GTest::gmock
  LABELS accuracy
  TIMEOUT 300)
