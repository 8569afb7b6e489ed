railvib_add_library(halfspace
  SOURCES
    src/bessel_sums.cpp
    src/gauss_legendre.cpp
    src/lamb_closed_form.cpp
    src/lamb_pulse.cpp
    src/site_response.cpp
    src/static_closed_form.cpp
    src/stiffness_matrices.cpp
    src/surface_response.cpp
    src/time_synthesis.cpp
    src/wavenumber_integration.cpp
  PUBLIC_LIBS railvib::common
  PRIVATE_LIBS PkgConfig::FFTW3 OpenMP::OpenMP_CXX fmt::fmt)
