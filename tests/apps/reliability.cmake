# Reliability tests of the CLI (docs/reliability.md): interrupted and resumed trials, one writer
# per folder, range messages, refused files and names, merge validation. Each runs the
# `omnidwa` binary as a subprocess (tests/apps/scripts/test_reliability_cli.py). Included from
# tests/CMakeLists.txt. The report's side: tools/report/test_incomplete.py.
if(TARGET omnidwa::sim)
  foreach(case interrupted_trials_resume second_writer_refused_and_sigterm_marks_incomplete cli_ranges
          bad_files_and_names merge_refuses_bad_inputs)
    add_test(NAME reliability.cli.${case}
      COMMAND ${CMAKE_COMMAND} -E env OMNIDWA=$<TARGET_FILE:omnidwa_cli> SOURCE=${PROJECT_SOURCE_DIR}
              WORK=${CMAKE_CURRENT_BINARY_DIR}/reliability/${case}
              /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apps/scripts/test_reliability_cli.py Cli.test_${case})
    set_tests_properties(reliability.cli.${case} PROPERTIES TIMEOUT 900 LABELS reliability)
  endforeach()
endif()
add_test(NAME report.incomplete COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/report/test_incomplete.py)
