# Issue 17: Gazebo worlds on the command line (scenarios/gazebo/house.sdf, our own test world):
# map-stats and make-world read the SDF file; check-path checks a scenario's path against its
# static map (exit 0 clear, 2 in collision). Included from tests/CMakeLists.txt.
set(omnidwa_gazebo_dir ${PROJECT_SOURCE_DIR}/scenarios/gazebo)
set(omnidwa_gazebo_out ${PROJECT_BINARY_DIR}/test-gazebo)
file(MAKE_DIRECTORY ${omnidwa_gazebo_out})
add_test(NAME gazebo.map_stats_reads_sdf
  COMMAND $<TARGET_FILE:omnidwa_cli> map-stats ${omnidwa_gazebo_dir}/house.sdf --model-path ${omnidwa_gazebo_dir}/models
          --plane-size 16 --no-cache)
set_tests_properties(gazebo.map_stats_reads_sdf PROPERTIES
  PASS_REGULAR_EXPRESSION "sdf world: +omnidwa_house .*7 models, 17 known collisions, 0 unknown.*voxels \\|O_obs\\|: +[1-9][0-9]*")
add_test(NAME gazebo.make_world_from_sdf
  COMMAND $<TARGET_FILE:omnidwa_cli> make-world ${omnidwa_gazebo_dir}/house.sdf --model-path ${omnidwa_gazebo_dir}/models
          --plane-size 16 --out ${omnidwa_gazebo_out}/house.stl)
set_tests_properties(gazebo.make_world_from_sdf PROPERTIES
  PASS_REGULAR_EXPRESSION "17 known collisions.*bounds \\[-2.000, -8.000, 0.000\\] .. \\[14.000, 8.000, 3.000\\] m")
add_test(NAME gazebo.model_path_missing_is_named
  COMMAND $<TARGET_FILE:omnidwa_cli> map-stats ${omnidwa_gazebo_dir}/house.sdf --no-cache)
set_tests_properties(gazebo.model_path_missing_is_named PROPERTIES
  ENVIRONMENT "GAZEBO_MODEL_PATH=;GZ_SIM_RESOURCE_PATH=;IGN_GAZEBO_RESOURCE_PATH="
  PASS_REGULAR_EXPRESSION "house.sdf: cannot resolve model://omnidwa_shelf: no such model in the model search path")
add_test(NAME gazebo.check_path_clear
  COMMAND $<TARGET_FILE:omnidwa_cli> check-path ${omnidwa_gazebo_dir}/house.yaml --no-cache)
set_tests_properties(gazebo.check_path_clear PROPERTIES
  PASS_REGULAR_EXPRESSION "narrowest point: +s = .*collision-free")
# A straight line through both doors hits the pillar: exit status 2, the first pose in collision
# before the pillar at x = 6, in JSON.
add_test(NAME gazebo.check_path_collision_exit_2
  COMMAND sh -c "\"$1\" check-path \"$2\" --no-cache --json --set 'path.spline.control_points=[[0, 0, 1.5], [12, 0, 1.5]]'; echo EXIT=$?"
          sh $<TARGET_FILE:omnidwa_cli> ${omnidwa_gazebo_dir}/house.yaml)
set_tests_properties(gazebo.check_path_collision_exit_2 PROPERTIES
  PASS_REGULAR_EXPRESSION "\"collision_free\": false.*\"first_collision\": {[^}]*\"position\": \\[[^0-9-]*5\\..*EXIT=2")
# `run` makes the same check on the map it built and warns before flying (1 s of flight here).
add_test(NAME gazebo.run_warns_when_the_path_collides
  COMMAND $<TARGET_FILE:omnidwa_cli> run ${omnidwa_gazebo_dir}/house.yaml --no-cache --out ${omnidwa_gazebo_out}/run_straight
          --set "path.spline.control_points=[[0, 0, 1.5], [12, 0, 1.5]]" --set simulation.timeout_s=1)
set_tests_properties(gazebo.run_warns_when_the_path_collides PROPERTIES
  PASS_REGULAR_EXPRESSION "warning: the global path collides with the static map \\(29 of 241 poses\\); first at s = 5\\.30 m")
