# Unit tests of solvers/common: case-file reading, shared blocks, CSV I/O, Fourier transforms.
railvib_add_test(common_unit_tests
  SOURCES case_editor_test.cpp case_reader_test.cpp csv_test.cpp shared_blocks_test.cpp fft_test.cpp
  LIBS railvib::common GTest::gmock
  LABELS unit)
