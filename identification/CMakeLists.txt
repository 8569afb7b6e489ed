# Site calibration from measurements (Ceres): the track from a measured receptance, the soil from
# falling-weight peak particle velocities, and the synthetic measurements that test them.
find_package(Ceres 2.1 REQUIRED)
railvib_add_library(identification
  SOURCES
    src/measurements.cpp
    src/uff58.cpp
    src/track_fit.cpp
    src/track_receptance_model.cpp
    src/falling_weight_model.cpp
    src/soil_fit.cpp
    src/gradient_probe.cpp
  PUBLIC_LIBS railvib::common railvib::vehicle_track railvib::halfspace Eigen3::Eigen
  PRIVATE_LIBS Ceres::ceres OpenMP::OpenMP_CXX fmt::fmt)
# The one unit that frees Eigen matrices Debian's Ceres allocated is built for generic x86-64,
# as the library is (src/gradient_probe.hpp: Eigen's heap alignment follows the instruction set).
if(NOT RAILVIB_ARCH STREQUAL "none")
  set_source_files_properties(src/gradient_probe.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64")
endif()
