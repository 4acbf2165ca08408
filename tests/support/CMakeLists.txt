# Helpers shared by the tests and the benchmarks: random matrices, the KDL peer chain.
find_package(orocos_kdl REQUIRED)
add_library(ntoa_test_support INTERFACE)
target_include_directories(ntoa_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(ntoa_test_support SYSTEM INTERFACE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(ntoa_test_support INTERFACE ntoa::firmware ${orocos_kdl_LIBRARIES})
