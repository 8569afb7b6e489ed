railvib_add_test(pipeline_unit_tests
  SOURCES converged_superposition_test.cpp
  LIBS railvib::pipeline railvib::halfspace railvib::test_support
  LABELS unit)

# The shipped case's converged band against a reference at twice it (about 25 s on two cores).
railvib_add_test(pipeline_accuracy_tests
  SOURCES shipped_case_band_test.cpp
  LIBS railvib::pipeline railvib::vehicle_track railvib::halfspace railvib::metrics railvib::test_support
  LABELS accuracy
  TIMEOUT 300)
