# omnidwa::experiments: the experiment harness above the simulator (Monte-Carlo trials, the
# weight-tuning sweep, statistics, benchmark scenes). Needs omnidwa::sim.
file(GLOB omnidwa_experiments_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(omnidwa_experiments ${omnidwa_experiments_srcs})
add_library(omnidwa::experiments ALIAS omnidwa_experiments)
set_target_properties(omnidwa_experiments PROPERTIES EXPORT_NAME experiments OUTPUT_NAME omnidwa_experiments)
target_include_directories(omnidwa_experiments PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(omnidwa_experiments PUBLIC omnidwa::sim omnidwa::io omnidwa::core PRIVATE TBB::tbb)
install(TARGETS omnidwa_experiments EXPORT omnidwaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
