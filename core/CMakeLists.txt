add_library(omnidwa_core
  src/geometry.cpp
  src/validation.cpp
  src/vehicle.cpp
  src/mesh.cpp
  src/mesh_sampling.cpp
  src/triangle_voxeliser.cpp
  src/voxel_grid.cpp
  src/obstacle_map.cpp
  src/local_map.cpp
  src/collision.cpp
  src/rollout.cpp
  src/dynamic_window.cpp
  src/sampler.cpp
  src/global_path.cpp
  src/cost_bounds.cpp
  src/cost_weights.cpp
  src/cost_terms.cpp
  src/planner_config.cpp
  src/planner.cpp
  src/planner/cycle_context.cpp
  src/planner/plain_evaluator.cpp
  src/planner/one_pass_evaluator.cpp
  src/planner/best_first_evaluator.cpp
  src/planner/rollout_log.cpp
  src/path_generation.cpp
  src/distance_field.cpp
  src/path_distance.cpp
  src/depth_frame.cpp
  src/observed_space.cpp
  src/path_recovery.cpp
  src/unknown_obstacles.cpp
  src/evasion.cpp
  src/supervisor.cpp
  src/blockage.cpp
  src/autonomy_stack.cpp
  src/state_prediction.cpp
  src/disturbance_observer.cpp
  src/tracking.cpp
  src/config/schema.cpp
  src/threat_memory.cpp
  src/facing_rule.cpp
)
add_library(omnidwa::core ALIAS omnidwa_core)
set_target_properties(omnidwa_core PROPERTIES EXPORT_NAME core OUTPUT_NAME omnidwa_core)
target_include_directories(omnidwa_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(omnidwa_core PUBLIC Eigen3::Eigen nanoflann::nanoflann TBB::tbb)
target_compile_features(omnidwa_core PUBLIC cxx_std_20)
# No errno from math functions, no FP traps, no symbol interposition (values unchanged): lets
# GCC vectorise the sqrt calls, selects and loads of the planner's batch loops (rollout.cpp,
# cost_bounds.cpp; -fopt-info-vec shows them).
target_compile_options(omnidwa_core PRIVATE -fno-math-errno -fno-trapping-math -fno-semantic-interposition)
install(TARGETS omnidwa_core EXPORT omnidwaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
