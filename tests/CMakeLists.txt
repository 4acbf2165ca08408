# SPDX-License-Identifier: Apache-2.0
# Debian's CppUTestConfig.cmake points at a non-existent include directory; its pkg-config file is right.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPUTEST REQUIRED IMPORTED_TARGET cpputest)

add_executable(ntoa-tests
  main.cpp
  firmware/svd_reference.cpp
  firmware/svd_test.cpp
  firmware/svd_shapes_test.cpp
  firmware/svd_float_test.cpp
  firmware/dense_qp_test.cpp
  firmware/velocity_damper_test.cpp
  firmware/clearance_test.cpp
  firmware/distance_branches_test.cpp
  firmware/kinematics_test.cpp
  firmware/robot_models_test.cpp
  firmware/pose_task_test.cpp
  firmware/joint_limits_test.cpp
  firmware/geometry_test.cpp
  firmware/avoidance_test.cpp
  firmware/control_test.cpp
  firmware/controller_api_test.cpp
  firmware/fixed_point_test.cpp
  firmware/protocol_test.cpp
  firmware/e2e_long_test.cpp
  firmware/setpoint_interpolator_test.cpp
  firmware/orientation_interpolator_test.cpp
  firmware/obstacle_track_test.cpp
  firmware/dbc_test.cpp
  hal/loopback_test.cpp
  hal/systick_clock_test.cpp
  firmware/pa10_loops.cpp
  firmware/loop_drive_samples_test.cpp
  firmware/loop_publishing_test.cpp
  firmware/loop_timing_test.cpp
  firmware/loop_configuration_test.cpp
  firmware/loop_controller_step_test.cpp
  firmware/cell_setpoints_test.cpp
  firmware/cell_obstacles_test.cpp
  firmware/cell_input_checks_test.cpp
  host_sim/reproduction_test.cpp
  host_sim/bus_run_test.cpp
  host_sim/cell_bus_test.cpp
  host_sim/drive_emulator_test.cpp
  host_sim/random_streams_test.cpp
  host_sim/soak_judge_test.cpp
  host_sim/refusal_test.cpp
  firmware/enum_names_test.cpp)
target_link_libraries(ntoa-tests PRIVATE ntoa::firmware ntoa::hal_loopback ntoa::sim ntoa_test_support PkgConfig::CPPUTEST ntoa_warnings)

# Under the sanitizers, the linear-algebra tests (the SVD's and the QP's random-matrix families) are built
# without UBSan's null and alignment checks: they instrument every reference Eigen binds, a third of these
# files' compile time. Their code, the fixed-size SVD and QP, runs in every
# controller of the other test files, which keep the whole UBSan set; ASan stays on here too.
if(NTOA_SANITIZED)
  set_source_files_properties(firmware/svd_reference.cpp firmware/svd_test.cpp firmware/svd_shapes_test.cpp
                              firmware/svd_float_test.cpp firmware/dense_qp_test.cpp
                              PROPERTIES COMPILE_OPTIONS "-fno-sanitize=null,alignment")
endif()
if(NTOA_URDF)
  # ntoa-robot imports every URDF of tests/support/urdf into a header at build time; the test includes them
  # and compares each model with kdl_parser's chain of the same file.
  set(imported_dir ${CMAKE_CURRENT_BINARY_DIR}/imported/ntoa/imported)
  set(imported_headers)
  foreach(robot_tip IN ITEMS pa10:base_link:tool0 iiwa14:base_link:tool0 panda:base_link:flange ur5e:base_link_inertia:wrist_3_tip wall_arm:world:gripper)
    string(REPLACE ":" ";" parts ${robot_tip})
    list(GET parts 0 robot)
    list(GET parts 1 base)
    list(GET parts 2 tip)
    set(urdf ${CMAKE_CURRENT_SOURCE_DIR}/support/urdf/${robot}.urdf)
    add_custom_command(OUTPUT ${imported_dir}/${robot}.hpp
                       COMMAND ${CMAKE_COMMAND} -E make_directory ${imported_dir}
                       COMMAND ntoa-robot ${urdf} --base ${base} --tip ${tip} --name ${robot} --header ${imported_dir}/${robot}.hpp
                       DEPENDS ntoa-robot ${urdf} VERBATIM)
    list(APPEND imported_headers ${imported_dir}/${robot}.hpp)
  endforeach()
  add_custom_target(ntoa-imported-robots DEPENDS ${imported_headers})
  target_sources(ntoa-tests PRIVATE firmware/urdf_reference_test.cpp host_sim/arm_runs_test.cpp
                                    host_sim/robot_block_runs_test.cpp)
  target_link_libraries(ntoa-tests PRIVATE ntoa_urdf_support)
  target_include_directories(ntoa-tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/imported)
  add_dependencies(ntoa-tests ntoa-imported-robots)
  add_test(NAME sim.RobotCommandLine COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/host_sim/robot_cli_test.sh $<TARGET_FILE:ntoa-robot>
           ${CMAKE_CURRENT_SOURCE_DIR}/support/urdf $<TARGET_FILE:ntoa-sim>)
endif()
target_compile_definitions(ntoa-tests PRIVATE NTOA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(ntoa-tests PRIVATE ${PROJECT_SOURCE_DIR}/hal/cortex_m/include)  # systick_clock.hpp: its arithmetic

# One CTest entry per CppUTest group, so ctest shows which capability failed. The groups are read from the
# sources (every TEST_GROUP(Name) of ntoa-tests), so a new group cannot be left out of CTest.
get_target_property(NTOA_TEST_SOURCES ntoa-tests SOURCES)
foreach(source IN LISTS NTOA_TEST_SOURCES)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${source})
  file(STRINGS ${source} declarations REGEX "^TEST_GROUP\\([A-Za-z0-9_]+\\)")
  foreach(declaration IN LISTS declarations)
    string(REGEX REPLACE "^TEST_GROUP\\(([A-Za-z0-9_]+)\\).*" "\\1" group "${declaration}")
    add_test(NAME unit.${group} COMMAND ntoa-tests -v -sg ${group})
  endforeach()
endforeach()

# The test files that instantiate the same firmware types compile as one unit per group (tests/unity_groups.cmake;
# the compile times: CHANGELOG.md, "Test command time"). The SVD and QP families, the robot
# models and the PA10 loops' explicit instantiations stay apart: they share little, and they are the longest files;
# so does fixed_point_test.cpp, which ntoa-fixed-ubsan-tests compiles too (a grouped file is a header to every target).
include(unity_groups.cmake)
ntoa_unity_group(ntoa-tests controller firmware/velocity_damper_test.cpp firmware/pose_task_test.cpp
                 firmware/joint_limits_test.cpp firmware/avoidance_test.cpp firmware/control_test.cpp
                 firmware/controller_api_test.cpp)
ntoa_unity_group(ntoa-tests geometry firmware/clearance_test.cpp firmware/distance_branches_test.cpp
                 firmware/geometry_test.cpp firmware/kinematics_test.cpp)
ntoa_unity_group(ntoa-tests protocol firmware/protocol_test.cpp firmware/e2e_long_test.cpp
                 firmware/setpoint_interpolator_test.cpp firmware/orientation_interpolator_test.cpp
                 firmware/obstacle_track_test.cpp firmware/dbc_test.cpp hal/loopback_test.cpp hal/systick_clock_test.cpp
                 firmware/enum_names_test.cpp)
ntoa_unity_group(ntoa-tests loop firmware/loop_drive_samples_test.cpp firmware/loop_publishing_test.cpp
                 firmware/loop_timing_test.cpp firmware/loop_configuration_test.cpp firmware/loop_controller_step_test.cpp
                 firmware/cell_setpoints_test.cpp firmware/cell_obstacles_test.cpp firmware/cell_input_checks_test.cpp)
ntoa_unity_group(ntoa-tests sim host_sim/reproduction_test.cpp host_sim/bus_run_test.cpp host_sim/cell_bus_test.cpp
                 host_sim/drive_emulator_test.cpp host_sim/random_streams_test.cpp host_sim/soak_judge_test.cpp
                 host_sim/refusal_test.cpp)
if(NTOA_URDF)
  ntoa_unity_group(ntoa-tests urdf firmware/urdf_reference_test.cpp host_sim/arm_runs_test.cpp
                   host_sim/robot_block_runs_test.cpp)
endif()

if(NOT NTOA_SANITIZED)
  # Allocation-free control step (its own program: it replaces the global allocation functions).
  add_executable(ntoa-no-alloc-test firmware/no_alloc_test.cpp)
  target_link_libraries(ntoa-no-alloc-test PRIVATE ntoa::firmware ntoa::sim ntoa_warnings)
  add_test(NAME unit.NoAllocation COMMAND ntoa-no-alloc-test)

  # cmake --install, then find_package(ntoa) from a separate project.
  add_test(NAME install.Consumer COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
           -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
           -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)
endif()

# Q32 x = 0.5 and Q32(3) * 0.5 must not compile (the control case must).
add_test(NAME compile.FixedMisuse COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER}
         -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/firmware/include -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/fixed_misuse.cpp
         -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/run.cmake)




# ntoa-sim on bad input and on a user scenario file.
add_test(NAME sim.CommandLine COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/host_sim/cli_test.sh $<TARGET_FILE:ntoa-sim>
         ${CMAKE_CURRENT_SOURCE_DIR}/host_sim/scenarios)
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " NTOA_RUNNER)
  set_tests_properties(sim.CommandLine PROPERTIES ENVIRONMENT "NTOA_RUNNER=${NTOA_RUNNER}")
endif()
# ntoa-candecode: crafted frames, wrong lengths, files that are not logs, bad arguments.
add_test(NAME sim.CanDecode COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/host_sim/candecode_test.sh $<TARGET_FILE:ntoa-candecode>)
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  set_tests_properties(sim.CanDecode PROPERTIES ENVIRONMENT "NTOA_RUNNER=${NTOA_RUNNER}")
endif()
# ntoa-dbc: the DBC of another arm's table, read by canmatrix; bad options.
add_test(NAME sim.DbcCommandLine COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/host_sim/dbc_cli_test.sh $<TARGET_FILE:ntoa-dbc>)
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  set_tests_properties(sim.DbcCommandLine PROPERTIES ENVIRONMENT "NTOA_RUNNER=${NTOA_RUNNER}")
endif()
# ntoa-soak's and ntoa-controller's command lines.
add_test(NAME sim.ToolCommandLines COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/host_sim/tools_cli_test.sh $<TARGET_FILE:ntoa-soak>
         $<TARGET_FILE:ntoa-controller>)
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  set_tests_properties(sim.ToolCommandLines PROPERTIES ENVIRONMENT "NTOA_RUNNER=${NTOA_RUNNER}")
endif()
# The whole reproduction end to end: every check against the paper, the JSON and the figures.
add_test(NAME sim.Reproduce COMMAND ntoa-sim reproduce --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce)
set_tests_properties(sim.Reproduce PROPERTIES FIXTURES_SETUP reproduce_out)
# The generated documents match that run: docs/reproduction.md's tables and the README's summary table.
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME docs.ReproductionCurrent COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/reproduction_docs.py --check ${CMAKE_CURRENT_BINARY_DIR}/reproduce)
  set_tests_properties(docs.ReproductionCurrent PROPERTIES FIXTURES_REQUIRED reproduce_out)
endif()

# The Q31.32 control step is integer-only: its object code holds no floating-point instruction.
add_library(ntoa_fixed_integer_only OBJECT firmware/fixed_integer_only.cpp)
target_link_libraries(ntoa_fixed_integer_only PRIVATE ntoa::firmware ntoa_warnings)
target_compile_options(ntoa_fixed_integer_only PRIVATE -fno-exceptions -fno-rtti)
add_test(NAME unit.FixedIntegerOnly COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${CMAKE_OBJDUMP} -DOBJECT=$<TARGET_OBJECTS:ntoa_fixed_integer_only>
         -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/check_no_float.cmake)

if(NOT NTOA_SANITIZED AND NOT CMAKE_CROSSCOMPILING)
  # The fixed-point arithmetic under UndefinedBehaviorSanitizer (shifts, overflow, conversions): the host's
  # build only (undefined behaviour is the language's, not the target's).
  add_executable(ntoa-fixed-ubsan-tests main.cpp firmware/fixed_point_test.cpp)
  target_link_libraries(ntoa-fixed-ubsan-tests PRIVATE ntoa::firmware ntoa_test_support PkgConfig::CPPUTEST ntoa_warnings)
  target_compile_options(ntoa-fixed-ubsan-tests PRIVATE -fsanitize=undefined -fno-sanitize-recover=all)
  target_link_options(ntoa-fixed-ubsan-tests PRIVATE -fsanitize=undefined)
  add_test(NAME unit.FixedPointUbsan COMMAND ntoa-fixed-ubsan-tests -g FixedPoint)
endif()

# The vcan suite: ntoa-controller and the drives (ntoa-sim --bus socketcan) as separate processes on a
# kernel vcan interface, can-utils interoperability, the port's error paths, every frame's length against
# docs/ntoa.dbc. Boots Debian's kernel under QEMU where this kernel has no CAN (tests/vcan/run_vcan_suite.sh).
# Its checks run in lock-step (ntoa-controller --lockstep), so no verdict depends on the machine's load;
# the wall-clock timing (SYNC period, latency, overruns) is reported in vcan/vcan_timing.json, not judged.
# vcan.SuiteUnderLoad runs the same checks beside twice as many CPU-bound processes as the machine has
# cores, which the script starts and always stops. About 40 s and 2 min on 2 cores (docs/vcan.md).
add_test(NAME vcan.Suite COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan/run_vcan_suite.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/vcan auto)
add_test(NAME vcan.SuiteUnderLoad COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan/run_vcan_suite.sh --load ${PROJECT_BINARY_DIR}
         ${CMAKE_CURRENT_BINARY_DIR}/vcan-load auto)
set_tests_properties(vcan.Suite vcan.SuiteUnderLoad PROPERTIES LABELS vcan TIMEOUT 900 RUN_SERIAL TRUE)

# The fault-injection soak: a million 1 kHz cycles on the loopback bus, every invariant checked each cycle
# and every frame fault judged one by one, for the controller in each scalar type (host_sim/soak/soak_main.cpp;
# scripts/soak.sh writes the summaries into docs/reliability.md).
# The sanitizer and emulator presets run shorter soaks (the same fault mix, NTOA_SOAK_CYCLES cycles).
set(NTOA_SOAK_CYCLES 1000000 CACHE STRING "Cycles of each sim.Soak* test")
if(NOT NTOA_SOAK_CYCLES MATCHES "^[1-9][0-9]*$")
  message(FATAL_ERROR "NTOA_SOAK_CYCLES must be a positive integer, not '${NTOA_SOAK_CYCLES}'")
endif()
foreach(scalar double float fixed)
  set(name sim.Soak)
  if(NOT scalar STREQUAL "double")
    string(REPLACE "fixed" "Fixed" suffix ${scalar})
    string(REPLACE "float" "Float" suffix ${suffix})
    set(name sim.Soak${suffix})
  endif()
  add_test(NAME ${name} COMMAND ntoa-soak --cycles ${NTOA_SOAK_CYCLES} --seed 1 --scalar ${scalar} --json ${CMAKE_CURRENT_BINARY_DIR}/soak-${scalar}.json)
  set_tests_properties(${name} PROPERTIES LABELS soak TIMEOUT 1200)
endforeach()
# Other arms, in the scalars the PA10's soak does not judge them in: the UR5e (6 drives) with an obstacle at
# its elbow in Q31.32, the Panda past a point in float.
add_test(NAME sim.SoakUr5eFixed COMMAND ntoa-soak --cycles ${NTOA_SOAK_CYCLES} --seed 2 --scalar fixed
         --scenario ${CMAKE_CURRENT_SOURCE_DIR}/host_sim/scenarios/ur5e_elbow.json --json ${CMAKE_CURRENT_BINARY_DIR}/soak-ur5e-fixed.json)
add_test(NAME sim.SoakPandaFloat COMMAND ntoa-soak --cycles ${NTOA_SOAK_CYCLES} --seed 3 --scalar float
         --scenario ${CMAKE_CURRENT_SOURCE_DIR}/host_sim/scenarios/panda_point.json --json ${CMAKE_CURRENT_BINARY_DIR}/soak-panda-float.json)
# An 8-joint robot block (standard DH, base and tool transforms) at 850 Hz: its table does not fit 1 kHz.
add_test(NAME sim.SoakEightJoints COMMAND ntoa-soak --cycles ${NTOA_SOAK_CYCLES} --seed 4 --rate 850
         --scenario ${CMAKE_CURRENT_SOURCE_DIR}/host_sim/scenarios/eight_joints.json --json ${CMAKE_CURRENT_BINARY_DIR}/soak-eight.json)
set_tests_properties(sim.SoakUr5eFixed sim.SoakPandaFloat sim.SoakEightJoints PROPERTIES LABELS soak TIMEOUT 1200)

# Static analysis of firmware/ and hal/ (tests/lint/run_lint.sh, .clang-tidy): zero findings, or a
# suppression with its reason beside it.
find_program(NTOA_CLANG_TIDY clang-tidy)
find_program(NTOA_CPPCHECK cppcheck)
if(NTOA_CLANG_TIDY AND NTOA_CPPCHECK AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME lint.ClangTidy COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lint/run_lint.sh clang-tidy)
  add_test(NAME lint.Cppcheck COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lint/run_lint.sh cppcheck)
  set_tests_properties(lint.ClangTidy lint.Cppcheck PROPERTIES LABELS lint TIMEOUT 600)
endif()

# No function longer than 80 lines in host_sim, apps, hal and firmware (tests/lint/function_length.py);
# every include of those layers points down (tests/lint/include_direction.py, docs/design.md).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME lint.FunctionLength COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/lint/function_length.py
           ${PROJECT_SOURCE_DIR}/host_sim ${PROJECT_SOURCE_DIR}/apps ${PROJECT_SOURCE_DIR}/hal ${PROJECT_SOURCE_DIR}/firmware)
  add_test(NAME lint.IncludeDirection COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/lint/include_direction.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(lint.FunctionLength lint.IncludeDirection PROPERTIES LABELS lint)
  # The house rules (tests/lint/house_rules.py): licence lines, no issue numbers, doc line widths, the README's
  # size and its API snippet (the one install.Consumer compiles), no firmware header over 300 lines, the C++
  # laid out as .clang-format says.
  foreach(test_and_rule Spdx:spdx NoIssueNumbers:issue-numbers DocLines:doc-lines ReadmeSize:readme ReadmeSnippet:readme-snippet
                        HeaderLength:header-length ClangFormat:clang-format)
    string(REPLACE ":" ";" test_and_rule ${test_and_rule})
    list(GET test_and_rule 0 name)
    list(GET test_and_rule 1 rule)
    add_test(NAME lint.${name} COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/lint/house_rules.py ${PROJECT_SOURCE_DIR} ${rule})
    set_tests_properties(lint.${name} PROPERTIES LABELS lint)
  endforeach()
endif()

# The on-target self-test program, built for the host: the same pass criteria as on the Cortex-M images.
add_executable(ntoa-selftest-host target/selftest.cpp)
target_link_libraries(ntoa-selftest-host PRIVATE ntoa::sim ntoa_warnings)
add_test(NAME target.SelfTestHost COMMAND ntoa-selftest-host)
