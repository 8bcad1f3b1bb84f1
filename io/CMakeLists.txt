find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
# Gazebo worlds (io::load_sdf_world): Debian 12 libsdformat-dev ships sdformat 12.
find_package(sdformat12 REQUIRED)

file(GLOB omnidwa_io_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(omnidwa_io ${omnidwa_io_srcs})
add_library(omnidwa::io ALIAS omnidwa_io)
set_target_properties(omnidwa_io PROPERTIES EXPORT_NAME io OUTPUT_NAME omnidwa_io)
target_include_directories(omnidwa_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# yaml-cpp, assimp, nlohmann-json and sdformat stay private: no heavy header leaks into users.
target_link_libraries(omnidwa_io PUBLIC omnidwa::core PRIVATE assimp::assimp yaml-cpp nlohmann_json::nlohmann_json sdformat12::sdformat12)
install(TARGETS omnidwa_io EXPORT omnidwaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
