cmake_minimum_required(VERSION 3.25)
project(omnidwa VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OMNIDWA_BUILD_TESTS "Build the test suite" ON)
option(OMNIDWA_BUILD_BENCH "Build Google Benchmark benchmarks" ON)
option(OMNIDWA_BUILD_APPS "Build the omnidwa command line" ON)
option(OMNIDWA_BUILD_SIM "Build the simulator (Embree, FCL)" ON)
option(OMNIDWA_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(OMNIDWA_NATIVE "Compile with -march=native (not portable)" OFF)
option(OMNIDWA_FUZZ "Build the libFuzzer targets in fuzz/ (clang; ASan + UBSan; scripts/fuzz.sh)" OFF)
option(OMNIDWA_UNITY "Unity-build the test executables and the CLI (a third of the build time; docs/architecture.md)" ON)
set(OMNIDWA_UNITY_BATCH 8 CACHE STRING "Source files per unity translation unit (0: one per target)")
option(OMNIDWA_BUILD_ROS "Build the ROS 1 nodes and rostests in ros/omnidwa_ros (scripts/install-deps.sh --ros; docs/ros.md)" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)
if(OMNIDWA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen's Memory.h assumes glibc malloc is 16-byte aligned only when __SANITIZE_ADDRESS__ is
  # not defined; under ASan it switches to its own offset ("handmade") aligned malloc. libompl.so
  # (not sanitized) then frees with plain free() an Eigen buffer that our instrumented code
  # allocated (ProjectionMatrix::ComputeRandom): a bad-free that exists only in this build. ASan's
  # malloc is 16-byte aligned on x86-64, so keep Eigen on plain malloc as in every other build.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(OMNIDWA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "OMNIDWA_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)  # see OMNIDWA_SANITIZE above
endif()
if(OMNIDWA_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(TBB REQUIRED)

include(GNUInstallDirs)
add_subdirectory(core)
add_subdirectory(io)
if(OMNIDWA_BUILD_SIM)
  add_subdirectory(global)       # omnidwa::global (OMPL), below sim
  add_subdirectory(sim)
  add_subdirectory(experiments)  # needs omnidwa::sim
endif()
if(OMNIDWA_BUILD_APPS)
  add_subdirectory(apps/omnidwa)
endif()
if(OMNIDWA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OMNIDWA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(OMNIDWA_BUILD_ROS)
  add_subdirectory(ros/omnidwa_ros)  # C++17 nodes over a C++20 bridge (docs/ros.md)
endif()
if(OMNIDWA_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- package export: find_package(omnidwa) -> omnidwa::core, omnidwa::io, omnidwa::sim,
# omnidwa::experiments
include(CMakePackageConfigHelpers)
install(EXPORT omnidwaTargets NAMESPACE omnidwa:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omnidwa)
configure_package_config_file(cmake/omnidwaConfig.cmake.in
  ${PROJECT_BINARY_DIR}/omnidwaConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omnidwa)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/omnidwaConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/omnidwaConfig.cmake ${PROJECT_BINARY_DIR}/omnidwaConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omnidwa)
