# The chain in memory (DESIGN.md "pipeline/"): the case read once, the stages as functions on
# in-memory types (track → soil → metrics), their run folders written by optional sinks, and the
# halfspace superposition at a band limit chosen by convergence.
#
# The Brussels T2000 case of datasets/ is compiled in as the default case (and the template of
# `railvib check --template`); run.json records the version and the git revision.
file(READ ${PROJECT_SOURCE_DIR}/datasets/brussels_t2000/case.toml RAILVIB_DEFAULT_CASE)
configure_file(src/default_case.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/default_case.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/datasets/brussels_t2000/case.toml)
set(RAILVIB_GIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/git_revision.hpp)
add_custom_target(railvib_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${RAILVIB_GIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitRevision.cmake
  BYPRODUCTS ${RAILVIB_GIT_HEADER}
  COMMENT "" VERBATIM)

railvib_add_library(pipeline
  SOURCES
    src/assess_stage.cpp
    src/calibration.cpp
    src/case.cpp
    src/converged_superposition.cpp
    src/fe_stage.cpp
    src/halfspace_stage.cpp
    src/simulate.cpp
    src/soil_output.cpp
    src/track_stage.cpp
  PUBLIC_LIBS railvib::common railvib::vehicle_track railvib::halfspace railvib::soil railvib::metrics
              railvib::validation railvib::identification nlohmann_json::nlohmann_json
  PRIVATE_LIBS fmt::fmt spdlog::spdlog OpenMP::OpenMP_CXX)
add_dependencies(railvib_pipeline railvib_git_revision)
target_include_directories(railvib_pipeline PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(railvib_pipeline PRIVATE RAILVIB_VERSION="${PROJECT_VERSION}")
