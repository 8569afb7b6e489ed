railvib_add_library(soil
  SOURCES
    src/absorbing_layer.cpp
    src/axisymmetric.cpp
    src/elastic_operator.cpp
    src/explicit_dynamics.cpp
    src/fe_simulation.cpp
    src/gmsh_import.cpp
    src/hemisphere_mesh.cpp
    src/hex8.cpp
    src/infinite_elements.cpp
    src/mesh.cpp
    src/surface.cpp
    src/volume_locator.cpp
    src/vtu_output.cpp
  PUBLIC_LIBS railvib::common Eigen3::Eigen
  PRIVATE_LIBS OpenMP::OpenMP_CXX fmt::fmt UMFPACK::UMFPACK)
