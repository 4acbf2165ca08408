# SPDX-License-Identifier: Apache-2.0
# The host simulator: the world the firmware controls, in rooms by what each part is:
#   world/        scenario files, noise, the plant and its integrator, the simulator, the truth monitor, reports
#   bus/          drive emulators, the fault injector, the in-process bus runs
#   socketcan/    the drives and the plant as a separate process on a SocketCAN interface
#   experiments/  the paper's reproduction (runs, checks, tables, figures)
#   soak/         the fault-injection soak and its judge
#   robot/        the URDF importer (ntoa-robot; with NTOA_URDF)
#   apps/         the simulator's program mains (on the command-line conventions of apps/cli)
# Public headers (the simulator's API) are in include/ntoa/sim/; room-internal ones beside their sources,
# included by room ("world/monitor.hpp").
find_package(nlohmann_json 3 REQUIRED)

# ntoa_scenario: a scenario, its noise and its run's options resolved, and the drive emulator; what the fuzz
# targets need, without the runs (so the fuzz build compiles neither the runs nor the cell's arm instances).
add_library(ntoa_scenario STATIC world/noise.cpp world/scenario.cpp world/run_options.cpp bus/drive_emulator.cpp)
target_include_directories(ntoa_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntoa_scenario PUBLIC ntoa::firmware ntoa::cell ntoa::hal_loopback nlohmann_json::nlohmann_json
                      PRIVATE ntoa_warnings)

add_library(ntoa_sim STATIC world/simulator.cpp world/report.cpp
            bus/fault_injector.cpp bus/bus_run.cpp bus/dbc_writer.cpp socketcan/socketcan_run.cpp
            experiments/reproduce.cpp experiments/paper_experiments.cpp experiments/paper_sections.cpp
            experiments/extended_section.cpp experiments/clearance_section.cpp experiments/cell_section.cpp
            experiments/clearance_study.cpp experiments/cell_study.cpp soak/receive_tap.cpp soak/soak_judge.cpp)
add_library(ntoa::sim ALIAS ntoa_sim)
target_include_directories(ntoa_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ntoa_sim PUBLIC ntoa_scenario ntoa::cell_arms ntoa::hal_linux PRIVATE ntoa_warnings)

add_executable(ntoa-sim apps/sim_main.cpp)
target_link_libraries(ntoa-sim PRIVATE ntoa::sim ntoa::cli ntoa_warnings)
target_include_directories(ntoa-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # experiments/reproduce.hpp
# The plotting scripts travel beside the executable (it finds them through its own path).
configure_file(plot/plot_run.py ${CMAKE_CURRENT_BINARY_DIR}/plot/plot_run.py COPYONLY)
configure_file(plot/plot_rounding.py ${CMAKE_CURRENT_BINARY_DIR}/plot/plot_rounding.py COPYONLY)
configure_file(plot/plot_clearance.py ${CMAKE_CURRENT_BINARY_DIR}/plot/plot_clearance.py COPYONLY)
configure_file(plot/plot_cell.py ${CMAKE_CURRENT_BINARY_DIR}/plot/plot_cell.py COPYONLY)

# candump log decoder and cansend frame crafter (the vcan suite's interoperability checks).
add_executable(ntoa-candecode apps/candecode_main.cpp)
target_link_libraries(ntoa-candecode PRIVATE ntoa::sim ntoa::cli ntoa_warnings)

# The DBC of the message table for an arm of J joints (docs/ntoa.dbc is the 7-joint arm's).
add_executable(ntoa-dbc apps/dbc_main.cpp)
target_link_libraries(ntoa-dbc PRIVATE ntoa::sim ntoa::cli ntoa_warnings)

# The fault-injection soak (docs/reliability.md): a million cycles on the loopback bus, every invariant
# checked each cycle, faults injected and detected per class.
add_executable(ntoa-soak soak/soak_main.cpp soak/soak_options.cpp soak/soak_faults.cpp soak/soak_report.cpp
               soak/allocation_counter.cpp)
target_link_libraries(ntoa-soak PRIVATE ntoa::sim ntoa::cli ntoa_warnings)
target_include_directories(ntoa-soak PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # soak/*.hpp

# The URDF importer: a URDF chain as a scenario robot block and a constexpr C++ header.
if(NTOA_URDF)
  add_executable(ntoa-robot apps/robot_main.cpp robot/urdf_import.cpp)
  target_include_directories(ntoa-robot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(ntoa-robot PRIVATE ntoa::firmware ntoa::cell ntoa::cli nlohmann_json::nlohmann_json PkgConfig::URDFDOM ntoa_warnings)
endif()
