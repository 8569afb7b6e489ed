# Vibration metrics and assessment (railvib::metrics): one-third-octave bands, ISO 8041-1 and
# DIN 45669-1 weightings, running RMS, KB, PPV and dominant frequency, the verdicts of DIN 4150-2,
# DIN 4150-3, the FTA manual and BS 6472-1, and the metrics files of `railvib assess`.
# FFTW is Debian's, found by cmake/RailvibDependencies.cmake; plans are made under the planner lock
# of railvib::common (fft.hpp).
railvib_add_library(metrics
  SOURCES
    src/assessment_options.cpp
    src/band_limit.cpp
    src/criteria.cpp
    src/kb.cpp
    src/levels.cpp
    src/metrics_output.cpp
    src/peak.cpp
    src/receiver_metrics.cpp
    src/receivers_csv.cpp
    src/running_rms.cpp
    src/spectral_filter.cpp
    src/third_octave.cpp
    src/weighting.cpp
  PUBLIC_LIBS railvib::common Eigen3::Eigen
  PRIVATE_LIBS PkgConfig::FFTW3 fmt::fmt nlohmann_json::nlohmann_json)
