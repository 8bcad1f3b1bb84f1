# omnidwa::global: OMPL global planning over the static map (issue 14). OMPL's CMake config
# (Debian 1.5.2) only sets variables (OMPL_INCLUDE_DIRS, OMPL_LIBRARIES) and no compile flags;
# its pkg-config file would add -std=c++14, so it is not used. OMPL (and Boost, which its
# headers include) stays private: no public header of omnidwa::global includes it.
find_package(ompl REQUIRED)
# OMPL_LIBRARIES also names Boost's serialization/filesystem/system .so files and ODE, which
# Debian's libompl-dev does not pull in (they are for linking OMPL statically); the shared
# libompl.so records its own dependencies, so only it is linked.
find_library(OMNIDWA_OMPL_LIBRARY NAMES ompl.${OMPL_VERSION} ompl PATHS ${OMPL_LIBRARY_DIRS} NO_DEFAULT_PATH REQUIRED)

file(GLOB omnidwa_global_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(omnidwa_global ${omnidwa_global_srcs})
add_library(omnidwa::global ALIAS omnidwa_global)
set_target_properties(omnidwa_global PROPERTIES EXPORT_NAME global OUTPUT_NAME omnidwa_global)
target_include_directories(omnidwa_global PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(omnidwa_global SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(omnidwa_global PUBLIC omnidwa::core PRIVATE ${OMNIDWA_OMPL_LIBRARY})
install(TARGETS omnidwa_global EXPORT omnidwaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
