railvib_add_test(vehicle_track_unit_tests
  SOURCES vehicle_test.cpp
  LIBS railvib::vehicle_track
  LABELS unit)
