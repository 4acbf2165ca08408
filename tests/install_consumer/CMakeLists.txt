# SPDX-License-Identifier: Apache-2.0
# A user's project: finds the installed ntoa package and links ntoa::firmware and ntoa::hal (the interfaces).
cmake_minimum_required(VERSION 3.22)
project(ntoa_consumer LANGUAGES CXX)
find_package(ntoa 0.1 REQUIRED)
if(NOT ntoa_LICENSE STREQUAL "Apache-2.0")
  message(FATAL_ERROR "the ntoa package names its licence as '${ntoa_LICENSE}', not Apache-2.0")
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ntoa::firmware ntoa::hal)
target_compile_options(consumer PRIVATE -fno-exceptions -fno-rtti -Wall -Wextra -Werror)
