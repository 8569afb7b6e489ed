railvib_add_test(soil_unit_tests
  SOURCES hex8_test.cpp mesh_test.cpp hemisphere_mesh_test.cpp elastic_operator_test.cpp explicit_dynamics_test.cpp
    gmsh_import_test.cpp volume_locator_test.cpp axisymmetric_test.cpp
  LIBS railvib::soil railvib::test_support OpenMP::OpenMP_CXX
  LABELS unit)
railvib_add_test(soil_accuracy_tests
  SOURCES lamb_fe_test.cpp static_far_field_test.cpp axisymmetric_frequency_test.cpp axisymmetric_static_test.cpp
    fe_load_band_test.cpp absorbing_layer_test.cpp
  LIBS railvib::soil railvib::halfspace railvib::test_support
  LABELS accuracy
  TIMEOUT 600)
