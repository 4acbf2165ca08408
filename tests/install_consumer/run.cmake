# SPDX-License-Identifier: Apache-2.0
# Installs the built project into a scratch prefix, then configures, builds and runs the consumer
# against it. Arguments: -DBUILD_DIR=<ntoa build> -DSOURCE_DIR=<this folder> -DWORK_DIR=<scratch>.
file(REMOVE_RECURSE ${WORK_DIR})
function(run_step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install-consumer step failed (${rc}): ${ARGN}")
  endif()
endfunction()
run_step(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
if(NOT EXISTS ${WORK_DIR}/prefix/share/doc/ntoa/LICENSE)
  message(FATAL_ERROR "install-consumer: the package installs no share/doc/ntoa/LICENSE")
endif()
# At the default level and as a user's release build (-O3 with every warning an error: the library's
# headers must not warn at any optimisation level).
foreach(config Default Release)
  set(build_type "")
  if(config STREQUAL "Release")
    set(build_type Release)
  endif()
  run_step(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build-${config} -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
           -DCMAKE_BUILD_TYPE=${build_type})
  run_step(${CMAKE_COMMAND} --build ${WORK_DIR}/build-${config})
  run_step(${WORK_DIR}/build-${config}/consumer)
endforeach()
