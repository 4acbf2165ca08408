# SPDX-License-Identifier: Apache-2.0
# The programs a Linux controller box runs, and what they share with the host tools:
#   cli/              the command-line conventions of every program (CLI11): ntoa::cli
#   cell/             the cell's configuration (robot, start, desired circle, obstacles, gains) read from a
#                     scenario file's cell fields: ntoa::cell
#   linux_controller/ ntoa-controller: the firmware's control loop on the Linux HAL (SocketCAN + POSIX clock)
# Everything here depends on firmware/ and hal/ only; host_sim/ builds on cli and cell, never the reverse.
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

add_library(ntoa_cli INTERFACE)
add_library(ntoa::cli ALIAS ntoa_cli)
target_include_directories(ntoa_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/cli/include)
target_link_libraries(ntoa_cli INTERFACE CLI11::CLI11 ntoa::firmware)

# The cell's configuration (scenario cell fields, robot blocks), and apart from it the controller and loop types
# of every arm (arm_instances_J.cpp), compiled once for all programs that include arm_instances.hpp.
add_library(ntoa_cell STATIC cell/cell_config.cpp cell/robot_block.cpp)
add_library(ntoa::cell ALIAS ntoa_cell)
target_include_directories(ntoa_cell PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cell/include)
target_link_libraries(ntoa_cell PUBLIC ntoa::firmware ntoa::hal nlohmann_json::nlohmann_json PRIVATE ntoa_warnings)
add_library(ntoa_cell_arms STATIC cell/arm_instances_6.cpp cell/arm_instances_7.cpp cell/arm_instances_8.cpp)
add_library(ntoa::cell_arms ALIAS ntoa_cell_arms)
target_link_libraries(ntoa_cell_arms PUBLIC ntoa::cell PRIVATE ntoa_warnings)

add_executable(ntoa-controller linux_controller/main.cpp linux_controller/controller_run.cpp)
target_link_libraries(ntoa-controller PRIVATE ntoa::cell_arms ntoa::cli ntoa::hal_linux ntoa::firmware ntoa_warnings)
