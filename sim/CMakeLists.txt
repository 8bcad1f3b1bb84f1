find_package(embree 3 REQUIRED)
find_package(fcl REQUIRED)
find_package(yaml-cpp REQUIRED)

file(GLOB omnidwa_sim_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(omnidwa_sim ${omnidwa_sim_srcs})
add_library(omnidwa::sim ALIAS omnidwa_sim)
set_target_properties(omnidwa_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME omnidwa_sim)
target_include_directories(omnidwa_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
)
# Embree, FCL and yaml-cpp stay private: no heavy header leaks into users of omnidwa::sim.
target_link_libraries(omnidwa_sim PUBLIC omnidwa::core omnidwa::io omnidwa::global TBB::tbb PRIVATE embree fcl yaml-cpp)
install(TARGETS omnidwa_sim EXPORT omnidwaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
