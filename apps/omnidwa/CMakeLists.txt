find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
file(GLOB omnidwa_cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT TARGET omnidwa::experiments)
  # Sub-commands that fly the simulator need omnidwa::sim; trials, sweeps, merges, reports
  # and the benchmark scenes need omnidwa::experiments (built with the simulator).
  list(FILTER omnidwa_cli_srcs EXCLUDE REGEX "cmd_(run|trials|sweep|report|merge|bench|config|plan_path)\\.cpp$")
endif()
add_executable(omnidwa_cli ${omnidwa_cli_srcs})
set_target_properties(omnidwa_cli PROPERTIES OUTPUT_NAME omnidwa)
target_link_libraries(omnidwa_cli PRIVATE omnidwa::core omnidwa::io CLI11::CLI11 fmt::fmt)
if(TARGET omnidwa::experiments)
  target_link_libraries(omnidwa_cli PRIVATE omnidwa::sim omnidwa::experiments)
  target_compile_definitions(omnidwa_cli PRIVATE OMNIDWA_HAVE_SIM=1)
endif()
install(TARGETS omnidwa_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(omnidwa_cli PRIVATE OMNIDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/omnidwa/scenarios)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/vehicles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/omnidwa/vehicles)
# `omnidwa report` runs the report package (tools/report/) from here when installed.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/report DESTINATION ${CMAKE_INSTALL_DATADIR}/omnidwa/tools
        PATTERN "__pycache__" EXCLUDE PATTERN "test_*.py" EXCLUDE)
