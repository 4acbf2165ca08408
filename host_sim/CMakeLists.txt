# The host simulator: the world the firmware controls (plant, paths, scenarios, noise, runners, reports).
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

add_library(ntoa_sim STATIC src/noise.cpp src/scenario.cpp src/simulator.cpp src/report.cpp src/reproduce.cpp
            src/drive_emulator.cpp src/fault_injector.cpp src/bus_run.cpp src/socketcan_run.cpp)
add_library(ntoa::sim ALIAS ntoa_sim)
target_include_directories(ntoa_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ntoa_sim PUBLIC ntoa::firmware ntoa::hal_loopback ntoa::hal_linux nlohmann_json::nlohmann_json PRIVATE ntoa_warnings)

# The program mains (apps/) share their command-line conventions (apps/cli_support.hpp, CLI11).
add_library(ntoa_cli INTERFACE)
target_include_directories(ntoa_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/apps)
target_link_libraries(ntoa_cli INTERFACE CLI11::CLI11)

add_executable(ntoa-sim apps/sim_main.cpp)
target_include_directories(ntoa-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ntoa-sim PRIVATE ntoa::sim ntoa_cli ntoa_warnings)
# The plotting scripts travel beside the executable (it finds them through its own path).
configure_file(plot/plot_run.py ${CMAKE_CURRENT_BINARY_DIR}/plot/plot_run.py COPYONLY)
configure_file(plot/plot_rounding.py ${CMAKE_CURRENT_BINARY_DIR}/plot/plot_rounding.py COPYONLY)

# The firmware application on the Linux HAL (SocketCAN), for vcan tests and Linux controller boxes.
add_executable(ntoa-controller src/controller_main.cpp)
target_link_libraries(ntoa-controller PRIVATE ntoa::sim ntoa::hal_linux ntoa_warnings)

# candump log decoder and cansend frame crafter (the vcan suite's interoperability checks).
add_executable(ntoa-candecode apps/candecode_main.cpp)
target_link_libraries(ntoa-candecode PRIVATE ntoa::sim ntoa_cli ntoa_warnings)

# The fault-injection soak (docs/reliability.md): a million cycles on the loopback bus, every invariant
# checked each cycle, faults injected and detected per class.
add_executable(ntoa-soak src/soak_main.cpp src/allocation_counter.cpp)
target_link_libraries(ntoa-soak PRIVATE ntoa::sim ntoa_cli ntoa_warnings)
