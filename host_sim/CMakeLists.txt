# The host simulator: the world the firmware controls (paths, plant, runners).
add_library(ntoa_sim INTERFACE)
add_library(ntoa::sim ALIAS ntoa_sim)
target_include_directories(ntoa_sim INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntoa_sim INTERFACE ntoa::firmware)

# ntoa-demo: the controller on the PA10 with the paper's point obstacle, 1 kHz, the three schemes.
add_executable(ntoa-demo src/demo_main.cpp)
target_link_libraries(ntoa-demo PRIVATE ntoa::sim ntoa_warnings)
