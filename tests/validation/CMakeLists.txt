# The validation studies of the paper (validation/), run as accuracy tests.
railvib_add_test(validation_accuracy_tests
  SOURCES domain_size_study_test.cpp
  LIBS railvib::validation railvib::soil railvib::common nlohmann_json::nlohmann_json
  LABELS accuracy
  TIMEOUT 900)
