# SPDX-License-Identifier: Apache-2.0
# ntoa::firmware - header templates plus a translation unit that instantiates them for the shipped
# robots and scalars, so the library itself is compiled with the firmware flags (-fno-exceptions -fno-rtti).
include(GNUInstallDirs)  # before the first use of CMAKE_INSTALL_INCLUDEDIR

add_library(ntoa_firmware STATIC src/instantiations.cpp)
add_library(ntoa::firmware ALIAS ntoa_firmware)
set_target_properties(ntoa_firmware PROPERTIES EXPORT_NAME firmware OUTPUT_NAME ntoa_firmware)
target_include_directories(ntoa_firmware PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ntoa_firmware PUBLIC cxx_std_17)
target_link_libraries(ntoa_firmware PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:ntoa_warnings>)
target_compile_options(ntoa_firmware PRIVATE -fno-exceptions -fno-rtti)
# The Q31.32 arithmetic without its Thumb-2 assembly kernels (fixed_point.hpp): for a compiler or core the
# kernels do not support, or to compare. The Cortex-M suites also build a portable self-test per core.
option(NTOA_PORTABLE_FIXED "Build the fixed-point arithmetic from its portable C++ definitions only" OFF)
if(NTOA_PORTABLE_FIXED)
  target_compile_definitions(ntoa_firmware PUBLIC NTOA_PORTABLE_FIXED)
endif()

include(CMakePackageConfigHelpers)
install(TARGETS ntoa_firmware EXPORT ntoaTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ntoa DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(NTOA_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ntoa)
install(EXPORT ntoaTargets NAMESPACE ntoa:: DESTINATION ${NTOA_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ntoaConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ntoaConfig.cmake INSTALL_DESTINATION ${NTOA_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ntoaConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ntoaConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/ntoaConfigVersion.cmake
  DESTINATION ${NTOA_CMAKE_DIR})
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/ntoa)
