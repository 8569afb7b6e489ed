# The railvib command-line program: a thin client of the pipeline library, one source file per
# verb (src/commands/), registered in one table (src/commands/verb_table.cpp). The verbs form the
# library railvib::commands; main.cpp is the program.
add_library(railvib_commands STATIC
  src/commands/assess.cpp
  src/commands/calibrate.cpp
  src/commands/check.cpp
  src/commands/halfspace.cpp
  src/commands/receptance.cpp
  src/commands/report.cpp
  src/commands/simulate.cpp
  src/commands/soil.cpp
  src/commands/track.cpp
  src/commands/validate.cpp
  src/commands/verb_table.cpp)
add_library(railvib::commands ALIAS railvib_commands)
target_include_directories(railvib_commands PUBLIC src)
target_compile_definitions(railvib_commands PUBLIC RAILVIB_VERSION="${PROJECT_VERSION}")
# `railvib report` runs the report generator of the source tree (RAILVIB_REPORT_SCRIPT overrides it).
target_compile_definitions(railvib_commands PRIVATE
  RAILVIB_REPORT_SCRIPT_DEFAULT="${PROJECT_SOURCE_DIR}/reports/railvib_report.py")
target_link_libraries(railvib_commands PUBLIC railvib::pipeline railvib::vehicle_track railvib::halfspace
                      railvib::soil railvib::validation railvib::validation_suite railvib::metrics railvib::identification railvib::common
                      nlohmann_json::nlohmann_json CLI11::CLI11 OpenMP::OpenMP_CXX spdlog::spdlog)
railvib_set_warnings(railvib_commands)

add_executable(railvib src/main.cpp)
target_link_libraries(railvib PRIVATE railvib::commands)
railvib_set_warnings(railvib)
