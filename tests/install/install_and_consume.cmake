# `cmake --install` of the build into a fresh prefix, then what a user does with it: a project of
# their own that finds railvib (find_package) and links railvib::pipeline, built and run; the
# installed program; the installed Python module. Run by ctest (tests/install/CMakeLists.txt) with
# BUILD_DIR, CONSUMER_DIR, WORK_DIR and PYTHON.
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "${what} failed (${code}):\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run_step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f bin/railvib lib/cmake/railvib/railvibConfig.cmake lib/cmake/railvib/railvibTargets.cmake
          include/railvib/pipeline/simulate.hpp share/railvib/reports/railvib_report.py share/doc/railvib/README.md
          lib/python3/dist-packages/railvib/__init__.py)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "the install lacks ${f}")
  endif()
endforeach()

run_step("configuring the consumer" ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/consumer -G Ninja
         -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run_step("building the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run_step("running the consumer" ${WORK_DIR}/consumer/consumer)
if(NOT step_output MATCHES "sleepers: 100" OR NOT step_output MATCHES "vehicle weight: 1\\.0000")
  message(FATAL_ERROR "the consumer printed:\n${step_output}")
endif()
message(STATUS "consumer: ${step_output}")

run_step("the installed program" ${prefix}/bin/railvib check)
if(NOT step_output MATCHES "valid")
  message(FATAL_ERROR "railvib check printed:\n${step_output}")
endif()
file(WRITE ${WORK_DIR}/import_railvib.py
     "import railvib\nprint(railvib.__file__)\nprint(railvib.Case.default()['vehicle.speed_m_per_s'])\n")
run_step("the installed Python module" ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/lib/python3/dist-packages
         ${PYTHON} ${WORK_DIR}/import_railvib.py)
if(NOT step_output MATCHES "${prefix}")
  message(FATAL_ERROR "the module imported is not the installed one:\n${step_output}")
endif()
