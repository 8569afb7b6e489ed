railvib_add_test(halfspace_unit_tests
  SOURCES
    bessel_sums_test.cpp
    lamb_closed_form_test.cpp
    lamb_pulse_test.cpp
    lamb_time_domain_test.cpp
    static_closed_form_test.cpp
    surface_response_test.cpp
    stiffness_matrices_test.cpp
    time_synthesis_test.cpp
    wavenumber_integration_test.cpp
  LIBS railvib::halfspace railvib::test_support
  LABELS unit)
