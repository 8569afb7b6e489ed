# Validation cases of railvib: each reproduces a study of the paper against this suite's references.
railvib_add_library(validation
  SOURCES
    src/domain_size_study.cpp
  PUBLIC_LIBS railvib::common railvib::soil
  PRIVATE_LIBS railvib::halfspace OpenMP::OpenMP_CXX fmt::fmt nlohmann_json::nlohmann_json)
