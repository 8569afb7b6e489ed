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

# The chain in memory on one and four threads: the same numbers bit for bit (about 10 s).
railvib_add_test(pipeline_threads_tests
  SOURCES simulate_threads_test.cpp
  LIBS railvib::pipeline railvib::common OpenMP::OpenMP_CXX
  LABELS accuracy
  TIMEOUT 300)
