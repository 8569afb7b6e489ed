# Writes ${OUTPUT} with the git revision of ${SOURCE_DIR} (run at every build, rewritten only
# when the revision or the dirty state changes, so nothing is rebuilt without need).
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse --short=12 HEAD
                OUTPUT_VARIABLE revision OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                RESULT_VARIABLE failed)
if(failed OR revision STREQUAL "")
  set(revision "unknown")
else()
  execute_process(COMMAND git -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
                  OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT changes STREQUAL "")
    set(revision "${revision}-modified")
  endif()
endif()
set(content "// Generated at build time by cmake/GitRevision.cmake: do not edit.\n#pragma once\nnamespace railvib::pipeline {\ninline constexpr const char* kGitRevision = \"${revision}\";\n}\n")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL content)
  file(WRITE "${OUTPUT}" "${content}")
endif()
