# A user's project: finds the installed ntoa package and links ntoa::firmware and ntoa::hal (the interfaces).
cmake_minimum_required(VERSION 3.22)
project(ntoa_consumer LANGUAGES CXX)
find_package(ntoa 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ntoa::firmware ntoa::hal)
target_compile_options(consumer PRIVATE -fno-exceptions -fno-rtti -Wall -Wextra -Werror)
