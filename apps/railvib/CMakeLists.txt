# The railvib command-line program. The Brussels T2000 case of datasets/ is compiled in as the
# default case and as the template printed by `railvib check --template`.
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

add_executable(railvib src/main.cpp src/commands.cpp src/validate_command.cpp src/calibrate_command.cpp src/simulate_command.cpp src/validation_suite.cpp src/report_command.cpp src/assess_command.cpp)
add_dependencies(railvib railvib_git_revision)
target_include_directories(railvib PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated src)
target_compile_definitions(railvib PRIVATE RAILVIB_VERSION="${PROJECT_VERSION}")
# `railvib report` runs the report generator of the source tree (RAILVIB_REPORT_SCRIPT overrides it).
target_compile_definitions(railvib PRIVATE
  RAILVIB_REPORT_SCRIPT_DEFAULT="${PROJECT_SOURCE_DIR}/reports/railvib_report.py")
target_link_libraries(railvib PRIVATE railvib::vehicle_track railvib::halfspace railvib::soil railvib::validation railvib::pipeline railvib::metrics railvib::identification railvib::common nlohmann_json::nlohmann_json CLI11::CLI11 OpenMP::OpenMP_CXX
                      spdlog::spdlog)
railvib_set_warnings(railvib)
