# `omnidwa view` (docs/viewer.md): the page of the default flight (flown with log.rollouts = 8),
# then the browser test: headless Chromium at two cycles, screenshots and the page's state
# checked against the log (tests/apps/scripts/check_viewer_page.py; skipped, with a message,
# only when Chromium is absent). Cost: the flight ~5 s, Chromium ~40-60 s on 2 cores.
# Included from tests/CMakeLists.txt.
find_program(OMNIDWA_CHROMIUM chromium)
set(omnidwa_view_dir ${CMAKE_CURRENT_BINARY_DIR}/viewer_test)
add_test(NAME viewer.clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${omnidwa_view_dir})
set_tests_properties(viewer.clean PROPERTIES FIXTURES_SETUP viewer_clean)
add_test(NAME viewer.flight
  COMMAND $<TARGET_FILE:omnidwa_cli> run ${PROJECT_SOURCE_DIR}/scenarios/default.yaml --set log.rollouts=8
          --out ${omnidwa_view_dir}/run --no-cache)
set_tests_properties(viewer.flight PROPERTIES FIXTURES_REQUIRED viewer_clean FIXTURES_SETUP viewer_flight)
add_test(NAME viewer.page COMMAND $<TARGET_FILE:omnidwa_cli> view ${omnidwa_view_dir}/run --out ${omnidwa_view_dir}/view.html)
set_tests_properties(viewer.page PROPERTIES FIXTURES_REQUIRED viewer_flight FIXTURES_SETUP viewer_page
  PASS_REGULAR_EXPRESSION "wrote .*view.html .*123 cycles \\(122 with rollouts\\)")
add_test(NAME viewer.browser
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/scripts/check_viewer_page.py ${omnidwa_view_dir}/view.html
          ${omnidwa_view_dir}/run/log.jsonl ${omnidwa_view_dir}/browser --chromium "${OMNIDWA_CHROMIUM}")
set_tests_properties(viewer.browser PROPERTIES FIXTURES_REQUIRED viewer_page SKIP_RETURN_CODE 77 TIMEOUT 600
  PASS_REGULAR_EXPRESSION "check_viewer_page: OK")
# Errors name the problem: a trials folder needs --trial, a missing three.js names the package,
# a folder without a log says so.
add_test(NAME viewer.missing_three
  COMMAND $<TARGET_FILE:omnidwa_cli> view ${omnidwa_view_dir}/run --three-dir ${omnidwa_view_dir}/no_three --out ${omnidwa_view_dir}/x.html)
set_tests_properties(viewer.missing_three PROPERTIES FIXTURES_REQUIRED viewer_flight
  PASS_REGULAR_EXPRESSION "three.js not found .*install Debian's libjs-three")
add_test(NAME viewer.no_log COMMAND $<TARGET_FILE:omnidwa_cli> view ${PROJECT_SOURCE_DIR}/scenarios)
set_tests_properties(viewer.no_log PROPERTIES PASS_REGULAR_EXPRESSION "log.jsonl not found")
# A trials folder (the report tests' two trials): without --trial the error lists the trials;
# with it, the trial's page (its scenario from the trials run's invocation.json).
add_test(NAME viewer.trials_needs_trial COMMAND $<TARGET_FILE:omnidwa_cli> view ${CMAKE_CURRENT_BINARY_DIR}/report_results/trials)
set_tests_properties(viewer.trials_needs_trial PROPERTIES FIXTURES_REQUIRED report_inputs
  PASS_REGULAR_EXPRESSION "is a trials folder \\(2 trials, trial_000 .. trial_001\\): pick one with --trial N")
add_test(NAME viewer.trial_page
  COMMAND $<TARGET_FILE:omnidwa_cli> view ${CMAKE_CURRENT_BINARY_DIR}/report_results/trials --trial 1 --out ${omnidwa_view_dir}/trial_1.html)
set_tests_properties(viewer.trial_page PROPERTIES FIXTURES_REQUIRED "report_inputs;viewer_clean"
  PASS_REGULAR_EXPRESSION "wrote .*trial_1.html")
# A world mesh beyond --max-triangles is decimated (the default world has 108 triangles).
add_test(NAME viewer.decimated
  COMMAND $<TARGET_FILE:omnidwa_cli> view ${omnidwa_view_dir}/run --max-triangles 60 --out ${omnidwa_view_dir}/decimated.html)
set_tests_properties(viewer.decimated PROPERTIES FIXTURES_REQUIRED viewer_flight
  PASS_REGULAR_EXPRESSION "world ([1-5][0-9]|[0-9]) triangles \\(decimated from 108\\)")
