# SPDX-License-Identifier: Apache-2.0
# Helpers shared by the tests and the benchmarks: random matrices, the KDL peer chain.
find_package(orocos_kdl REQUIRED)
add_library(ntoa_test_support INTERFACE)
target_include_directories(ntoa_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(ntoa_test_support SYSTEM INTERFACE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(ntoa_test_support INTERFACE ntoa::firmware ${orocos_kdl_LIBRARIES})

# The URDF peer: Debian's kdl_parser (its CMake package needs ROS's ament, so it is found by hand) and
# urdfdom (found at the top level).
if(NTOA_URDF)
  find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)
  find_library(KDL_PARSER_LIBRARY kdl_parser REQUIRED)
  add_library(ntoa_urdf_support INTERFACE)
  target_include_directories(ntoa_urdf_support SYSTEM INTERFACE ${KDL_PARSER_INCLUDE_DIR})
  target_link_libraries(ntoa_urdf_support INTERFACE ntoa_test_support ${KDL_PARSER_LIBRARY} PkgConfig::URDFDOM)
endif()
