# CLI tests of `omnidwa config` and `--set`: the reference table in docs/scenarios.md is the
# program's output; a bad --set names the key and the allowed range. Included from tests/CMakeLists.txt.
if(TARGET omnidwa::sim)
  add_test(NAME config.schema_matches_docs
    COMMAND ${CMAKE_COMMAND} -DOMNIDWA=$<TARGET_FILE:omnidwa_cli> -DDOC=${PROJECT_SOURCE_DIR}/docs/scenarios.md
            -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/scripts/check_schema_doc.cmake)
  add_test(NAME config.set_out_of_range
    COMMAND $<TARGET_FILE:omnidwa_cli> run ${PROJECT_SOURCE_DIR}/scenarios/default.yaml --no-cache --set planner.sampler.samples=0)
  set_tests_properties(config.set_out_of_range PROPERTIES
    PASS_REGULAR_EXPRESSION "--set planner.sampler.samples=0: planner.sampler.samples must be in \\[1, 1000000\\], got 0")
  add_test(NAME config.set_unknown_key
    COMMAND $<TARGET_FILE:omnidwa_cli> run ${PROJECT_SOURCE_DIR}/scenarios/default.yaml --no-cache --set planner.sampler.sample=10)
  set_tests_properties(config.set_unknown_key PROPERTIES
    PASS_REGULAR_EXPRESSION "--set planner.sampler.sample=10: unknown key 'sample' in 'scenario.planner.sampler' \\(did you mean 'samples'")
  add_test(NAME config.resolved_settings
    COMMAND $<TARGET_FILE:omnidwa_cli> config ${PROJECT_SOURCE_DIR}/scenarios/paper/e6_centred.yaml
            --set planner.weights.agile.clear=1 --set name=e6_centred_wc1)
  set_tests_properties(config.resolved_settings PROPERTIES
    PASS_REGULAR_EXPRESSION "name = e6_centred_wc1.*planner.weights.agile.clear = 1\n.*supervisor.stall_time_s = 10\n")
endif()

# `run --trial DIR/trial_NNN` replays one randomised trial exactly: the same log and summary.
if(TARGET omnidwa::sim)
  set(omnidwa_replay_dir ${CMAKE_CURRENT_BINARY_DIR}/replay)
  add_test(NAME replay.trials
    COMMAND $<TARGET_FILE:omnidwa_cli> trials ${PROJECT_SOURCE_DIR}/scenarios/paper/e6_centred.yaml -n 2 -j 1 --json
            --set planner.sampler.samples=1000 --out ${omnidwa_replay_dir} --cache-dir ${CMAKE_CURRENT_BINARY_DIR}/replay_cache)
  set_tests_properties(replay.trials PROPERTIES FIXTURES_SETUP omnidwa_replay)
  add_test(NAME replay.run_trial
    COMMAND $<TARGET_FILE:omnidwa_cli> run --trial ${omnidwa_replay_dir}/trial_001 --json --out ${omnidwa_replay_dir}/rerun_001
            --cache-dir ${CMAKE_CURRENT_BINARY_DIR}/replay_cache)
  set_tests_properties(replay.run_trial PROPERTIES FIXTURES_REQUIRED omnidwa_replay FIXTURES_SETUP omnidwa_replay_run
    PASS_REGULAR_EXPRESSION "\"outcome\"")  # any outcome: the replay must only be identical
  add_test(NAME replay.identical
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/compare_logs.py ${omnidwa_replay_dir}/trial_001 ${omnidwa_replay_dir}/rerun_001)
  set_tests_properties(replay.identical PROPERTIES FIXTURES_REQUIRED omnidwa_replay_run PASS_REGULAR_EXPRESSION "^identical")
endif()
