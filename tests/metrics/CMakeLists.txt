# Tests of validation/metrics: the conformance values of IEC 61260-1, ISO 8041-1, DIN 45669-1,
# DIN 4150-2/-3, the FTA manual and BS 6472-1 (metrics-and-formats §4), energy checks of the band
# analysis, control cases that must fail, and the metrics files.
railvib_add_test(metrics_tests
  SOURCES
    third_octave_test.cpp
    weighting_test.cpp
    running_rms_test.cpp
    kb_test.cpp
    criteria_test.cpp
    peak_test.cpp
    band_limit_test.cpp
    receiver_metrics_test.cpp
  LIBS railvib::metrics railvib::common nlohmann_json::nlohmann_json GTest::gmock
  LABELS unit
  TIMEOUT 120)
