# Site calibration from measurements (Ceres): the track from a measured receptance, the soil from
# falling-weight peak particle velocities, and the synthetic measurements that test them.
find_package(Ceres 2.1 REQUIRED)
railvib_add_library(identification
  SOURCES
    src/measurements.cpp
    src/uff58.cpp
    src/track_fit.cpp
    src/track_receptance_model.cpp
    src/soil_fit.cpp
  PUBLIC_LIBS railvib::common railvib::vehicle_track railvib::halfspace Eigen3::Eigen
  PRIVATE_LIBS Ceres::ceres OpenMP::OpenMP_CXX fmt::fmt)
