railvib_add_library(common
  SOURCES src/case_editor.cpp src/case_reader.cpp src/csv.cpp src/fft.cpp src/shared_blocks.cpp
  PUBLIC_LIBS Eigen3::Eigen fmt::fmt
  PRIVATE_LIBS tomlplusplus::tomlplusplus PkgConfig::FFTW3)
