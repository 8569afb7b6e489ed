# The validation suite (railvib validate): its loop and record, and the cases that run the whole
# chain through the pipeline (tram, calibration) or read a case (domain-size, lysmer-absorption).
# Above the pipeline: it runs the stages as a user does.
railvib_add_library(validation_suite
  SOURCES src/suite.cpp src/study_cases.cpp
  PUBLIC_LIBS railvib::validation railvib::common
  PRIVATE_LIBS railvib::pipeline railvib::metrics railvib::halfspace fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json)
