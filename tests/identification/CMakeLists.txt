# Tests of the site calibration (identification/).
railvib_add_test(identification_io_tests
  SOURCES measurements_test.cpp uff58_test.cpp
  LIBS railvib::identification railvib::common
  LABELS unit)
railvib_add_test(identification_track_tests
  SOURCES track_fit_test.cpp
  LIBS railvib::identification railvib::vehicle_track railvib::common
  LABELS accuracy
  TIMEOUT 600)
railvib_add_test(identification_soil_tests
  SOURCES soil_fit_test.cpp soil_broadband_test.cpp
  LIBS railvib::identification railvib::halfspace railvib::common
  LABELS accuracy
  TIMEOUT 600)
# Coverage of the ±2σ intervals over 20 seeded noise draws (minutes): run in CI only.
railvib_add_test(identification_coverage_tests
  SOURCES track_coverage_test.cpp soil_coverage_test.cpp
  LIBS railvib::identification railvib::vehicle_track railvib::halfspace railvib::common
  LABELS slow
  TIMEOUT 3600)
