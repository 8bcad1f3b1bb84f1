# CLI tests of `omnidwa plan-path` (issue 14): a path file the scenario format reads, and the
# named errors (start / goal in collision naming the sphere and the obstacle point, no path
# within the budget). Included from tests/CMakeLists.txt.
if(TARGET omnidwa::sim)
  set(omnidwa_pp_dir ${CMAKE_CURRENT_BINARY_DIR}/plan_path)
  file(MAKE_DIRECTORY ${omnidwa_pp_dir})
  add_test(NAME plan_path.default_world
    COMMAND $<TARGET_FILE:omnidwa_cli> plan-path ${PROJECT_SOURCE_DIR}/scenarios/default.yaml --out ${omnidwa_pp_dir}/default.yaml)
  set_tests_properties(plan_path.default_world PROPERTIES FIXTURES_SETUP omnidwa_plan_path
    PASS_REGULAR_EXPRESSION "planner:     bitstar.*length:      1[1-4]\\.[0-9]+ m")
  # The written file is a path the scenario reader takes (path.file), flown to the goal.
  add_test(NAME plan_path.fly_written_path
    COMMAND $<TARGET_FILE:omnidwa_cli> run ${PROJECT_SOURCE_DIR}/scenarios/default.yaml --no-cache --json
            --set "path={file: ${omnidwa_pp_dir}/default.yaml}" --out ${omnidwa_pp_dir}/flight)
  set_tests_properties(plan_path.fly_written_path PROPERTIES FIXTURES_REQUIRED omnidwa_plan_path
    PASS_REGULAR_EXPRESSION "\"outcome\": \"success\"")
  add_test(NAME plan_path.goal_in_collision
    COMMAND $<TARGET_FILE:omnidwa_cli> plan-path ${PROJECT_SOURCE_DIR}/scenarios/default.yaml --goal 4 0.5 1.5 --out ${omnidwa_pp_dir}/x.yaml)
  set_tests_properties(plan_path.goal_in_collision PROPERTIES WILL_FAIL FALSE
    PASS_REGULAR_EXPRESSION "goal_in_collision: goal \\(4.000, 0.500, 1.500\\) \\(yaw 0.0 deg, level\\) is in collision: sphere [0-9]+ \\(centre .*static obstacle point")
  add_test(NAME plan_path.start_in_collision
    COMMAND $<TARGET_FILE:omnidwa_cli> plan-path ${PROJECT_SOURCE_DIR}/scenarios/default.yaml --start 7 -1 1.5 --out ${omnidwa_pp_dir}/x.yaml)
  set_tests_properties(plan_path.start_in_collision PROPERTIES PASS_REGULAR_EXPRESSION "start_in_collision: start \\(7.000, -1.000, 1.500\\)")
  add_test(NAME plan_path.no_path
    COMMAND $<TARGET_FILE:omnidwa_cli> plan-path ${PROJECT_SOURCE_DIR}/scenarios/escape/closed_room.yaml --iterations 1500 --out ${omnidwa_pp_dir}/x.yaml)
  set_tests_properties(plan_path.no_path PROPERTIES PASS_REGULAR_EXPRESSION "no_path: no path found by bitstar within 1500 iterations")
endif()
