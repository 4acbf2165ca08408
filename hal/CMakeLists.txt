# SPDX-License-Identifier: Apache-2.0
# The HAL: interfaces (include/) and the ports that implement them.
include(GNUInstallDirs)
# The interfaces are installed with the firmware (ntoa::hal in the ntoa package): a user's firmware implements
# them for its own board and runs the control-loop application on them.
add_library(ntoa_hal INTERFACE)
add_library(ntoa::hal ALIAS ntoa_hal)
set_target_properties(ntoa_hal PROPERTIES EXPORT_NAME hal)
target_include_directories(ntoa_hal INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ntoa_hal INTERFACE ntoa_firmware)  # frame lengths (ntoa/protocol/frame_length.hpp)
install(TARGETS ntoa_hal EXPORT ntoaTargets)
install(DIRECTORY include/ntoa DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_library(ntoa_hal_loopback INTERFACE)
add_library(ntoa::hal_loopback ALIAS ntoa_hal_loopback)
target_include_directories(ntoa_hal_loopback INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/loopback/include)
target_link_libraries(ntoa_hal_loopback INTERFACE ntoa::hal)

# The Linux port: SocketCAN and the POSIX clock (host and aarch64 Linux controllers).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_library(ntoa_hal_linux STATIC linux/src/socketcan_port.cpp linux/src/posix_clock.cpp)
  add_library(ntoa::hal_linux ALIAS ntoa_hal_linux)
  target_include_directories(ntoa_hal_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/linux/include)
  target_link_libraries(ntoa_hal_linux PUBLIC ntoa::hal PRIVATE ntoa::firmware ntoa_warnings)  # enum_names.hpp
endif()

# The Cortex-M port: startup, linker script, semihosting, SysTick clock (bare-metal builds only).
if(CMAKE_SYSTEM_NAME STREQUAL "Generic" AND CMAKE_SYSTEM_PROCESSOR STREQUAL "arm")
  add_library(ntoa_hal_cortex_m STATIC cortex_m/src/startup.cpp cortex_m/src/semihosting.cpp)
  add_library(ntoa::hal_cortex_m ALIAS ntoa_hal_cortex_m)
  target_include_directories(ntoa_hal_cortex_m PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m/include)
  target_link_libraries(ntoa_hal_cortex_m PUBLIC ntoa::hal PRIVATE ntoa_warnings)
  target_link_options(ntoa_hal_cortex_m INTERFACE -T${CMAKE_CURRENT_SOURCE_DIR}/cortex_m/mps2.ld)
  set(NTOA_MPS2_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m/mps2.ld PARENT_SCOPE)
endif()
