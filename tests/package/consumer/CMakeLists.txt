# A downstream project that uses the INSTALLED omnidwa package (tests/package/package_test.cmake).
cmake_minimum_required(VERSION 3.25)
project(omnidwa_consumer LANGUAGES CXX)

# The version to ask for; the package tests also ask for an incompatible one (must fail).
set(OMNIDWA_CONSUMER_REQUIRES 0.1 CACHE STRING "omnidwa version passed to find_package")
find_package(omnidwa ${OMNIDWA_CONSUMER_REQUIRES} REQUIRED)
message(STATUS "omnidwa ${omnidwa_VERSION} found in ${omnidwa_DIR}")

# Make sure the package came from the prefix under test, not from some other install.
if(OMNIDWA_CONSUMER_EXPECTED_PREFIX)
  cmake_path(IS_PREFIX OMNIDWA_CONSUMER_EXPECTED_PREFIX "${omnidwa_DIR}" NORMALIZE from_prefix)
  if(NOT from_prefix)
    message(FATAL_ERROR "omnidwa_DIR=${omnidwa_DIR} is not under ${OMNIDWA_CONSUMER_EXPECTED_PREFIX}")
  endif()
endif()
set(_targets omnidwa::core omnidwa::io)
if(omnidwa_HAVE_SIM)
  list(APPEND _targets omnidwa::sim omnidwa::experiments)
endif()
foreach(t ${_targets})
  if(NOT TARGET ${t})
    message(FATAL_ERROR "the omnidwa package does not define ${t}")
  endif()
endforeach()

add_executable(omnidwa_consumer main.cpp)
# io is linked too (unused) so that its link-only dependencies must resolve from the package.
target_link_libraries(omnidwa_consumer PRIVATE omnidwa::core omnidwa::io)
if(omnidwa_HAVE_SIM)
  # experiments (and through it sim, with its link-only Embree and FCL) from the package.
  target_link_libraries(omnidwa_consumer PRIVATE omnidwa::experiments)
  target_compile_definitions(omnidwa_consumer PRIVATE OMNIDWA_CONSUMER_EXPERIMENTS=1)
endif()
