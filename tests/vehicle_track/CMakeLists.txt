railvib_add_test(vehicle_track_unit_tests
  SOURCES vehicle_test.cpp track_structure_test.cpp contact_profile_test.cpp
  LIBS railvib::vehicle_track
  LABELS unit)

railvib_add_test(vehicle_track_accuracy_tests
  SOURCES static_receptance_test.cpp integration_test.cpp jacobian_start_test.cpp
  LIBS railvib::vehicle_track
  LABELS accuracy)

railvib_add_test(vehicle_track_case_tests
  SOURCES case_blocks_test.cpp
  LIBS railvib::vehicle_track GTest::gmock
  LABELS unit)
