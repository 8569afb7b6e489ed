railvib_add_library(halfspace
  SOURCES src/lamb_closed_form.cpp src/stiffness_matrices.cpp
  PUBLIC_LIBS railvib::common)
