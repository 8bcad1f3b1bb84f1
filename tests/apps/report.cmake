# CLI tests of `omnidwa trials`, `sweep`, `merge` and `report` (the package tools/report/): a
# tiny results folder made by real runs of a short scenario (2 m straight path, few samples),
# then `omnidwa report` on it, then checks that the PNGs are real PNG files (signature, > 5 kB)
# and that report.md has the paper-vs-ours table; the package's own tests
# (tools/report/test_paper_table.py: the paper's figures from paper_figures.json, experiments
# by recorded fields). Included from tests/CMakeLists.txt; the same file is the checker when
# run as `cmake -DDIR=... -P report.cmake`.

if(CMAKE_SCRIPT_MODE_FILE)
  # ---- checker (script mode)
  foreach(png trajectories_report_short trajectories_run e1_fig1_loop_time e3_weight_tuning success_rates)
    set(f ${DIR}/plots/${png}.png)
    if(NOT EXISTS ${f})
      message(FATAL_ERROR "report: ${f} was not written")
    endif()
    file(READ ${f} sig LIMIT 8 HEX)
    if(NOT sig STREQUAL "89504e470d0a1a0a")
      message(FATAL_ERROR "report: ${f} is not a PNG file (first bytes ${sig})")
    endif()
    file(SIZE ${f} size)
    if(size LESS 5000)
      message(FATAL_ERROR "report: ${f} is only ${size} bytes")
    endif()
    message(STATUS "${png}.png: PNG, ${size} bytes")
  endforeach()
  file(READ ${DIR}/report.md md)
  # Every experiment E1-E7 has its rows, "not run" when the folder holds no input for them.
  foreach(needle "| experiment | metric | paper | ours |" "| E1 computational performance |" "| E2 velocity sampling |"
                 "| E3 weight tuning |" "| E4 dense-waypoint path |" "| E5 slot gaps |"
                 "| E6 Agile mode | off-centre: success, w_clear 1, w_head 0 | 79.3 % | not run |"
                 "| E6 Agile mode | centred: success, w_clear 1, w_head 0 | 41.4 % | not run |"
                 "| E7 evasion, static obstacles | collision-free direction found and flown, no contact | all trials | not run |"
                 "| E7 evasion during path following | control back to the 6D-DWA, path resumed to its end | all trials | not run |"
                 "| report_short | 2 |")
    string(FIND "${md}" "${needle}" at)
    if(at LESS 0)
      message(FATAL_ERROR "report: report.md lacks '${needle}'")
    endif()
  endforeach()
  # The run and the trials recorded the scenario's experiment and labels.
  foreach(f run/summary.json trials/trials.json trials/scenario.json)
    file(READ ${DIR}/${f} j)
    string(FIND "${j}" "\"experiment\": \"report_test\"" at)
    if(at LESS 0)
      message(FATAL_ERROR "report: ${DIR}/${f} does not record the scenario's experiment")
    endif()
  endforeach()
  # The run's log writes enums by name: the transition's reason and detail.
  file(READ ${DIR}/run/log.jsonl log)
  string(FIND "${log}" "\"reason\":\"goal_reached\",\"detail\":\"goal reached: progress" at)
  if(at LESS 0)
    message(FATAL_ERROR "report: ${DIR}/run/log.jsonl has no goal_reached transition with its detail")
  endif()
  # `omnidwa run` recorded the single run's scenario (with its --set overrides).
  file(READ ${DIR}/run/scenario.json sj)
  string(FIND "${sj}" "\"set\": []" at)
  if(at LESS 0)
    message(FATAL_ERROR "report: ${DIR}/run/scenario.json is not the run's recorded scenario geometry")
  endif()
  # `omnidwa report` wrote the run's replay page and report.md links it.
  if(NOT EXISTS ${DIR}/run/view.html)
    message(FATAL_ERROR "report: ${DIR}/run/view.html (the replay page) was not written")
  endif()
  string(FIND "${md}" "[view.html](run/view.html)" at)
  if(at LESS 0)
    message(FATAL_ERROR "report: report.md does not link run/view.html")
  endif()
  return()
endif()

# ---- test definitions (included)
set(omnidwa_report_inputs ${CMAKE_CURRENT_BINARY_DIR}/report_inputs)
set(omnidwa_report_dir ${CMAKE_CURRENT_BINARY_DIR}/report_results)
file(WRITE ${omnidwa_report_inputs}/short.yaml
"# Written by tests/apps/report.cmake: a short scenario for the report tests.
name: report_short
experiment: report_test
labels: {path: short}
seed: 3
vehicle: ${PROJECT_SOURCE_DIR}/vehicles/omnicopter.yaml
world:
  known_meshes: [${PROJECT_SOURCE_DIR}/scenarios/worlds/box_offset.stl]
path:
  waypoints:
    - {position: [0.0, 0, 1.5]}
    - {position: [0.5, 0, 1.5]}
    - {position: [1.0, 0, 1.5]}
    - {position: [1.5, 0, 1.5]}
    - {position: [2.0, 0, 1.5]}
planner:
  sampler: {kind: adaptive, samples: 300}
simulation:
  timeout_s: 15
supervisor:
  stall_time_s: 8
randomization:
  start_position_m: [0.05, 0.05, 0.0]
")
# A bench.json fixture in the format of `omnidwa bench --json` (made-up numbers, labelled as
# such: this tests the plotting, not the planner).
file(WRITE ${omnidwa_report_inputs}/bench.json
"[
 {\"backend\": \"fixture\", \"samples\": 1000, \"obstacles\": 0, \"threads\": 1, \"median_ms\": 10.0, \"p99_ms\": 11.0},
 {\"backend\": \"fixture\", \"samples\": 1000, \"obstacles\": 50, \"threads\": 1, \"median_ms\": 60.0, \"p99_ms\": 66.0},
 {\"backend\": \"fixture\", \"samples\": 1000, \"obstacles\": 100, \"threads\": 1, \"median_ms\": 110.0, \"p99_ms\": 121.0},
 {\"backend\": \"fixture\", \"samples\": 20000, \"obstacles\": 0, \"threads\": 1, \"median_ms\": 92.0, \"p99_ms\": 95.0},
 {\"backend\": \"fixture\", \"samples\": 20000, \"obstacles\": 50, \"threads\": 1, \"median_ms\": 192.0, \"p99_ms\": 199.0},
 {\"fit\": true, \"backend\": \"fixture\", \"threads\": 1, \"samples\": 20000, \"a\": 0.002, \"b\": 0.092, \"crossing_obstacles\": 54.0}
]
")

add_test(NAME report.clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${omnidwa_report_dir})
set_tests_properties(report.clean PROPERTIES FIXTURES_SETUP report_clean)
add_test(NAME report.input_run
  COMMAND $<TARGET_FILE:omnidwa_cli> run ${omnidwa_report_inputs}/short.yaml --out ${omnidwa_report_dir}/run --no-cache)
add_test(NAME report.input_trials
  COMMAND $<TARGET_FILE:omnidwa_cli> trials ${omnidwa_report_inputs}/short.yaml -n 2 -j 2 --out ${omnidwa_report_dir}/trials --no-cache)
add_test(NAME report.input_bench COMMAND ${CMAKE_COMMAND} -E copy ${omnidwa_report_inputs}/bench.json ${omnidwa_report_dir}/bench.json)
# A two-shard sweep and its merge (the merged file is what the report reads).
foreach(k 1 2)
  add_test(NAME report.input_sweep_shard${k}
    COMMAND $<TARGET_FILE:omnidwa_cli> sweep ${omnidwa_report_inputs}/short.yaml --grid goal=20:40:20,head=10:30:20
            -n 1 -j 2 --shard ${k}/2 --out ${omnidwa_report_dir}/shards/s${k}.json --no-cache)
  set_tests_properties(report.input_sweep_shard${k} PROPERTIES FIXTURES_REQUIRED report_clean FIXTURES_SETUP report_shard${k}
    PASS_REGULAR_EXPRESSION "2 of 4 configurations")
endforeach()
add_test(NAME report.input_merge
  COMMAND $<TARGET_FILE:omnidwa_cli> merge ${omnidwa_report_dir}/shards/s1.json ${omnidwa_report_dir}/shards/s2.json
          --out ${omnidwa_report_dir}/sweep.json)
set_tests_properties(report.input_merge PROPERTIES FIXTURES_REQUIRED "report_shard1;report_shard2" FIXTURES_SETUP report_inputs
  PASS_REGULAR_EXPRESSION "4 of 4 configurations.*relative weights +goal")
add_test(NAME report.merge_missing_shard_fails
  COMMAND $<TARGET_FILE:omnidwa_cli> merge ${omnidwa_report_dir}/shards/s1.json --out ${omnidwa_report_dir}/never.json)
set_tests_properties(report.merge_missing_shard_fails PROPERTIES FIXTURES_REQUIRED report_shard1
  PASS_REGULAR_EXPRESSION "missing shard\\(s\\): 2/2")
set_tests_properties(report.input_run report.input_trials report.input_bench PROPERTIES
  FIXTURES_REQUIRED report_clean FIXTURES_SETUP report_inputs)
set_tests_properties(report.input_trials PROPERTIES PASS_REGULAR_EXPRESSION "success rate +[0-9]+/2")

add_test(NAME report.report
  COMMAND $<TARGET_FILE:omnidwa_cli> report ${omnidwa_report_dir} --scenario-dir ${omnidwa_report_inputs})
set_tests_properties(report.report PROPERTIES FIXTURES_REQUIRED report_inputs FIXTURES_SETUP report_done
  PASS_REGULAR_EXPRESSION "wrote .*report.md")
add_test(NAME report.check_outputs COMMAND ${CMAKE_COMMAND} -DDIR=${omnidwa_report_dir} -P ${CMAKE_CURRENT_LIST_FILE})
set_tests_properties(report.check_outputs PROPERTIES FIXTURES_REQUIRED report_done)

# The report package's unit tests (no build products needed).
add_test(NAME report.paper_table COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/report/test_paper_table.py)
# Installed where the CLI looks for it (share/omnidwa/tools/report).
add_test(NAME report.install_package
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${CMAKE_CURRENT_BINARY_DIR}/report_install)
set_tests_properties(report.install_package PROPERTIES FIXTURES_SETUP report_installed)
add_test(NAME report.installed_package_found
  COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_CURRENT_BINARY_DIR}/report_install/share/omnidwa/tools/report/paper_figures.json)
set_tests_properties(report.installed_package_found PROPERTIES FIXTURES_REQUIRED report_installed
  PASS_REGULAR_EXPRESSION "\"e6.off_clear1_head0\"")

# scripts/paper.sh checks PAPER_ONLY before it builds, runs or deletes anything.
add_test(NAME report.paper_sh_bad_stage
  COMMAND ${CMAKE_COMMAND} -E env PAPER_ONLY=e6,e9 PAPER_SKIP_BUILD=1 PAPER_OUT=${CMAKE_CURRENT_BINARY_DIR}/paper_never
          bash ${PROJECT_SOURCE_DIR}/scripts/paper.sh)
set_tests_properties(report.paper_sh_bad_stage PROPERTIES PASS_REGULAR_EXPRESSION "PAPER_ONLY: unknown stage 'e9'")

# Bad input fails with a message naming it.
add_test(NAME report.missing_dir_fails COMMAND $<TARGET_FILE:omnidwa_cli> report ${omnidwa_report_dir}/does_not_exist)
set_tests_properties(report.missing_dir_fails PROPERTIES WILL_FAIL TRUE)
add_test(NAME report.trials_json_only_json
  COMMAND $<TARGET_FILE:omnidwa_cli> trials ${omnidwa_report_inputs}/short.yaml -n 1 --json --no-logs --no-cache
          --out ${CMAKE_CURRENT_BINARY_DIR}/report_json_only)
set_tests_properties(report.trials_json_only_json PROPERTIES FIXTURES_REQUIRED report_clean
  PASS_REGULAR_EXPRESSION "^{\n  \"scenario\": \"report_short\"")
add_test(NAME report.sweep_bad_grid_fails
  COMMAND $<TARGET_FILE:omnidwa_cli> sweep ${omnidwa_report_inputs}/short.yaml --grid goal=10:x:5 --no-cache)
set_tests_properties(report.sweep_bad_grid_fails PROPERTIES PASS_REGULAR_EXPRESSION "token 'goal=10:x:5'")
# Issue 20: the calibration study's table (tools/calibration_table.py): verdicts against the
# Wilson interval, pooling, ranking, E5 gap passes from logs, the empty-folder error.
add_test(NAME calibration.table COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/test_calibration_table.py)
