# SPDX-License-Identifier: Apache-2.0
# On-target images for one Cortex-M core (NTOA_CPU): the closed-loop self-test and the controller alone,
# run under qemu-system-arm with semihosting; the heap check on the linked ELFs; the budget report.
if(NTOA_CPU STREQUAL "cortex-m3")
  set(NTOA_TARGET_SCALAR ntoa::Q32)
  set(NTOA_QEMU_MACHINE mps2-an385)
elseif(NTOA_CPU STREQUAL "cortex-m4f")
  set(NTOA_TARGET_SCALAR float)
  set(NTOA_QEMU_MACHINE mps2-an386)
else()
  set(NTOA_TARGET_SCALAR double)
  set(NTOA_QEMU_MACHINE mps2-an500)
endif()

set(NTOA_TARGET_FLAGS -O2 -fstack-usage -fcallgraph-info=su)

add_executable(ntoa-selftest.elf selftest.cpp ${PROJECT_SOURCE_DIR}/host_sim/bus/drive_emulator.cpp)
target_include_directories(ntoa-selftest.elf PRIVATE ${PROJECT_SOURCE_DIR}/host_sim/include ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(ntoa-selftest.elf PRIVATE NTOA_SCALAR=${NTOA_TARGET_SCALAR})
target_compile_options(ntoa-selftest.elf PRIVATE ${NTOA_TARGET_FLAGS})
target_link_libraries(ntoa-selftest.elf PRIVATE ntoa::firmware ntoa::hal_loopback ntoa::hal_cortex_m ntoa_warnings)
target_link_options(ntoa-selftest.elf PRIVATE -Wl,-Map=ntoa-selftest.map)

# The same self-test in Q31.32 with the portable arithmetic only (NTOA_PORTABLE_FIXED): on the M3 the twin
# of the image above, on the M4F and M7 the fixed-point build of a core that could take either.
add_executable(ntoa-selftest-portable.elf selftest.cpp ${PROJECT_SOURCE_DIR}/host_sim/bus/drive_emulator.cpp)
target_include_directories(ntoa-selftest-portable.elf PRIVATE ${PROJECT_SOURCE_DIR}/host_sim/include ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(ntoa-selftest-portable.elf PRIVATE NTOA_SCALAR=ntoa::Q32 NTOA_PORTABLE_FIXED)
target_compile_options(ntoa-selftest-portable.elf PRIVATE ${NTOA_TARGET_FLAGS})
target_link_libraries(ntoa-selftest-portable.elf PRIVATE ntoa::firmware ntoa::hal_loopback ntoa::hal_cortex_m ntoa_warnings)

# The controller alone: the paper's scheme (the budget image), and the same with the joint-limit term.
foreach(image IN ITEMS ntoa-controller ntoa-controller-limits)
  add_executable(${image}.elf controller_image.cpp)
  target_compile_options(${image}.elf PRIVATE ${NTOA_TARGET_FLAGS})
  target_link_libraries(${image}.elf PRIVATE ntoa::firmware ntoa::hal_cortex_m ntoa_warnings)
endforeach()
target_compile_definitions(ntoa-controller.elf PRIVATE NTOA_SCALAR=${NTOA_TARGET_SCALAR} NTOA_CONTROLLER_FEATURES=kPaperScheme)
target_compile_definitions(ntoa-controller-limits.elf PRIVATE NTOA_SCALAR=${NTOA_TARGET_SCALAR} NTOA_CONTROLLER_FEATURES=kJointLimitTerm)

# The Franka Panda's pose-task step (m = 6) alone, in the core's scalar type: the budget rows of the pose task.
add_executable(ntoa-pose-step.elf pose_step.cpp)
target_include_directories(ntoa-pose-step.elf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(ntoa-pose-step.elf PRIVATE NTOA_SCALAR=${NTOA_TARGET_SCALAR})
target_compile_options(ntoa-pose-step.elf PRIVATE ${NTOA_TARGET_FLAGS})
target_link_libraries(ntoa-pose-step.elf PRIVATE ntoa::firmware ntoa::hal_cortex_m ntoa_warnings)

# The Thumb-2 fixed-point kernels against their portable definitions, on every core (all are Thumb-2).
add_executable(ntoa-fixed-kernels.elf fixed_kernels.cpp)
target_compile_options(ntoa-fixed-kernels.elf PRIVATE ${NTOA_TARGET_FLAGS})
target_link_libraries(ntoa-fixed-kernels.elf PRIVATE ntoa::firmware ntoa::hal_cortex_m ntoa_warnings)

set(NTOA_QEMU qemu-system-arm -M ${NTOA_QEMU_MACHINE} -nographic -monitor none -serial none
    -semihosting-config enable=on,target=native -icount shift=0)
add_test(NAME target.SelfTest COMMAND ${NTOA_QEMU} -kernel $<TARGET_FILE:ntoa-selftest.elf>)
set_tests_properties(target.SelfTest PROPERTIES PASS_REGULAR_EXPRESSION "SELFTEST PASS" TIMEOUT 900)
add_test(NAME target.SelfTestPortable COMMAND ${NTOA_QEMU} -kernel $<TARGET_FILE:ntoa-selftest-portable.elf>)
set_tests_properties(target.SelfTestPortable PROPERTIES PASS_REGULAR_EXPRESSION "kernels: portable(.|\n)*SELFTEST PASS" TIMEOUT 900)
string(REGEX REPLACE "f$" "" NTOA_CPU_FLAG ${NTOA_CPU})  # cortex-m4f -> -mcpu=cortex-m4
add_test(NAME target.KernelGuard COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DCPU=${NTOA_CPU_FLAG}
         -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/firmware/include -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/kernel_guard.cpp
         -P ${CMAKE_CURRENT_SOURCE_DIR}/kernel_guard.cmake)
add_test(NAME target.FixedKernels COMMAND ${NTOA_QEMU} -kernel $<TARGET_FILE:ntoa-fixed-kernels.elf>)
set_tests_properties(target.FixedKernels PROPERTIES PASS_REGULAR_EXPRESSION "FIXED KERNELS PASS" TIMEOUT 300)
add_test(NAME target.ControllerImage COMMAND ${NTOA_QEMU} -kernel $<TARGET_FILE:ntoa-controller.elf>)
add_test(NAME target.ControllerImageWithJointLimits COMMAND ${NTOA_QEMU} -kernel $<TARGET_FILE:ntoa-controller-limits.elf>)
set_tests_properties(target.ControllerImage target.ControllerImageWithJointLimits PROPERTIES
                     PASS_REGULAR_EXPRESSION "controller image ran" TIMEOUT 120)
add_test(NAME target.PoseStep COMMAND ${NTOA_QEMU} -kernel $<TARGET_FILE:ntoa-pose-step.elf>)
set_tests_properties(target.PoseStep PROPERTIES PASS_REGULAR_EXPRESSION "POSE STEP PASS" TIMEOUT 600)
add_test(NAME target.NoHeap COMMAND ${CMAKE_COMMAND} -DNM=arm-none-eabi-nm
         -DIMAGES=$<TARGET_FILE:ntoa-selftest.elf>;$<TARGET_FILE:ntoa-controller.elf>;$<TARGET_FILE:ntoa-controller-limits.elf>;$<TARGET_FILE:ntoa-pose-step.elf>
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_heap.cmake)
string(JOIN " " NTOA_QEMU_LINE ${NTOA_QEMU})
# Flash, RAM, worst-case stack of the control step and instructions per step, as JSON for docs/performance.md.
add_test(NAME target.Budget COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/budget.py --cpu ${NTOA_CPU} --build ${CMAKE_BINARY_DIR}
         --selftest $<TARGET_FILE:ntoa-selftest.elf> --controller $<TARGET_FILE:ntoa-controller.elf>
         --controller-with-joint-limits $<TARGET_FILE:ntoa-controller-limits.elf> --pose-step $<TARGET_FILE:ntoa-pose-step.elf>
         --qemu "${NTOA_QEMU_LINE}" --out ${CMAKE_BINARY_DIR}/budget-${NTOA_CPU}.json)
set_tests_properties(target.Budget PROPERTIES TIMEOUT 900 DEPENDS target.SelfTest LABELS budget)

# The instructions-per-tick factor target.Budget uses, checked on a loop of known length.
add_executable(ntoa-icount-calibration.elf icount_calibration.cpp)
target_compile_options(ntoa-icount-calibration.elf PRIVATE -O2)
target_link_libraries(ntoa-icount-calibration.elf PRIVATE ntoa::hal_cortex_m ntoa_warnings)
add_test(NAME target.IcountCalibration COMMAND ${NTOA_QEMU} -kernel $<TARGET_FILE:ntoa-icount-calibration.elf>)
set_tests_properties(target.IcountCalibration PROPERTIES PASS_REGULAR_EXPRESSION "CALIBRATION PASS" TIMEOUT 60)
