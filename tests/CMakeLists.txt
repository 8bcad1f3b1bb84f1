find_package(GTest REQUIRED)
include(GoogleTest)

# A few larger test executables, one per library (DESIGN.md: prefer few executables).
# Each concept has its own file tests/unit/<lib>/test_<concept>.cpp.
add_library(omnidwa_test_support INTERFACE)
target_include_directories(omnidwa_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(omnidwa_test_support INTERFACE
  OMNIDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OMNIDWA_BINARY_DIR="${PROJECT_BINARY_DIR}")

function(omnidwa_test_exe name glob)
  file(GLOB srcs CONFIGURE_DEPENDS ${glob})
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${ARGN} omnidwa_test_support GTest::gtest GTest::gtest_main GTest::gmock)
  # Unity build (OMNIDWA_UNITY): a test file keeps its helpers in
  # `namespace { namespace OMNIDWA_UNITY_ID {`, a name unique per file, so that helpers of the
  # same name in two files of one executable do not clash (docs/architecture.md, "Build").
  if(OMNIDWA_UNITY)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${OMNIDWA_UNITY_BATCH}
                                             UNITY_BUILD_UNIQUE_ID OMNIDWA_UNITY_ID)
  else()
    target_compile_definitions(${name} PRIVATE OMNIDWA_UNITY_ID=file_local)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    PROPERTIES LABELS "${name}" DISCOVERY_TIMEOUT 60)
endfunction()

omnidwa_test_exe(omnidwa_core_tests ${CMAKE_CURRENT_SOURCE_DIR}/unit/core/*.cpp omnidwa::core)
omnidwa_test_exe(omnidwa_io_tests ${CMAKE_CURRENT_SOURCE_DIR}/unit/io/*.cpp omnidwa::core omnidwa::io)
if(OMNIDWA_BUILD_SIM)
  omnidwa_test_exe(omnidwa_global_tests ${CMAKE_CURRENT_SOURCE_DIR}/unit/global/*.cpp omnidwa::core omnidwa::io omnidwa::global)
  omnidwa_test_exe(omnidwa_sim_tests ${CMAKE_CURRENT_SOURCE_DIR}/unit/sim/*.cpp omnidwa::core omnidwa::io omnidwa::sim)
  omnidwa_test_exe(omnidwa_experiments_tests ${CMAKE_CURRENT_SOURCE_DIR}/unit/experiments/*.cpp
    omnidwa::core omnidwa::io omnidwa::sim omnidwa::experiments)
  omnidwa_test_exe(omnidwa_integration_tests ${CMAKE_CURRENT_SOURCE_DIR}/integration/*.cpp
    omnidwa::core omnidwa::io omnidwa::sim omnidwa::experiments)
endif()
if(OMNIDWA_BUILD_APPS)
  file(GLOB app_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cmake)
  foreach(f ${app_tests})
    include(${f})
  endforeach()
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/package/CMakeLists.txt)
  include(${CMAKE_CURRENT_SOURCE_DIR}/package/package_test.cmake OPTIONAL)
endif()
