railvib_add_test(halfspace_unit_tests
  SOURCES lamb_closed_form_test.cpp stiffness_matrices_test.cpp
  LIBS railvib::halfspace
  LABELS unit)
