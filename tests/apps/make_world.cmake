# CLI tests of `omnidwa make-world` (byte-for-byte reproducible output, bad input rejected)
# and a `omnidwa map-stats` smoke test with the cache. Included from tests/CMakeLists.txt.
set(omnidwa_worlds_dir ${CMAKE_CURRENT_BINARY_DIR}/worlds)

add_test(NAME make_world.prepare_dir COMMAND ${CMAKE_COMMAND} -E make_directory ${omnidwa_worlds_dir})
set_tests_properties(make_world.prepare_dir PROPERTIES FIXTURES_SETUP make_world_dir)

foreach(kind wall box gaps room default)
  foreach(run a b)
    add_test(NAME make_world.${kind}.write_${run}
      COMMAND $<TARGET_FILE:omnidwa_cli> make-world ${kind} --out ${omnidwa_worlds_dir}/${kind}_${run}.stl)
    set_tests_properties(make_world.${kind}.write_${run} PROPERTIES
      FIXTURES_REQUIRED make_world_dir FIXTURES_SETUP make_world_${kind}
      PASS_REGULAR_EXPRESSION "wrote .*${kind}_${run}.stl: world '${kind}'")
  endforeach()
  add_test(NAME make_world.${kind}.reproducible
    COMMAND ${CMAKE_COMMAND} -E compare_files ${omnidwa_worlds_dir}/${kind}_a.stl ${omnidwa_worlds_dir}/${kind}_b.stl)
  set_tests_properties(make_world.${kind}.reproducible PROPERTIES FIXTURES_REQUIRED make_world_${kind})
endforeach()

# Options change the output (so the comparison above is not trivially true) ...
add_test(NAME make_world.wall.distance_changes_output
  COMMAND ${CMAKE_COMMAND} -E compare_files ${omnidwa_worlds_dir}/wall_a.stl ${omnidwa_worlds_dir}/wall_d6.stl)
add_test(NAME make_world.wall.write_d6
  COMMAND $<TARGET_FILE:omnidwa_cli> make-world wall --distance 6 --floor --out ${omnidwa_worlds_dir}/wall_d6.stl)
set_tests_properties(make_world.wall.write_d6 PROPERTIES
  FIXTURES_REQUIRED make_world_dir FIXTURES_SETUP make_world_wall_d6 PASS_REGULAR_EXPRESSION "24 triangles")
set_tests_properties(make_world.wall.distance_changes_output PROPERTIES
  FIXTURES_REQUIRED "make_world_wall;make_world_wall_d6" WILL_FAIL TRUE)

# ... and bad input fails: an unknown kind, an option the kind does not use, a missing --out.
add_test(NAME make_world.unknown_kind_fails
  COMMAND $<TARGET_FILE:omnidwa_cli> make-world nonsense --out x.stl WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(make_world.unknown_kind_fails PROPERTIES WILL_FAIL TRUE)
add_test(NAME make_world.option_not_for_kind_fails
  COMMAND $<TARGET_FILE:omnidwa_cli> make-world wall --slot-height 0.5 --out ${omnidwa_worlds_dir}/never.stl)
set_tests_properties(make_world.option_not_for_kind_fails PROPERTIES WILL_FAIL TRUE FIXTURES_REQUIRED make_world_dir)
add_test(NAME make_world.missing_out_fails COMMAND $<TARGET_FILE:omnidwa_cli> make-world wall)
set_tests_properties(make_world.missing_out_fails PROPERTIES WILL_FAIL TRUE)

# map-stats on a generated world: miss into a fresh cache, then hit.
set(omnidwa_map_cache ${omnidwa_worlds_dir}/cache)
add_test(NAME make_world.map_stats.clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${omnidwa_map_cache})
set_tests_properties(make_world.map_stats.clean PROPERTIES FIXTURES_SETUP make_world_cache_clean)
add_test(NAME make_world.map_stats.miss
  COMMAND $<TARGET_FILE:omnidwa_cli> map-stats ${omnidwa_worlds_dir}/gaps_a.stl --cache-dir ${omnidwa_map_cache})
set_tests_properties(make_world.map_stats.miss PROPERTIES
  FIXTURES_REQUIRED "make_world_gaps;make_world_cache_clean" FIXTURES_SETUP make_world_cache_filled
  PASS_REGULAR_EXPRESSION "triangles: +144 .*cache: +miss")
add_test(NAME make_world.map_stats.hit
  COMMAND $<TARGET_FILE:omnidwa_cli> map-stats ${omnidwa_worlds_dir}/gaps_b.stl --cache-dir ${omnidwa_map_cache})
set_tests_properties(make_world.map_stats.hit PROPERTIES
  FIXTURES_REQUIRED "make_world_gaps;make_world_cache_filled"
  PASS_REGULAR_EXPRESSION "triangles: +144 .*method: +from the triangles.*voxels \\|O_obs\\|: +[1-9][0-9]* .*cache: +hit")
# --densify: the paper's densify-then-voxelise, another cache key (a miss after the default's
# miss and hit), and its densified points printed.
add_test(NAME make_world.map_stats.densify
  COMMAND $<TARGET_FILE:omnidwa_cli> map-stats ${omnidwa_worlds_dir}/gaps_b.stl --densify --cache-dir ${omnidwa_map_cache})
set_tests_properties(make_world.map_stats.densify PROPERTIES
  FIXTURES_REQUIRED "make_world_gaps;make_world_cache_filled" DEPENDS make_world.map_stats.hit
  PASS_REGULAR_EXPRESSION "densified points: +[1-9][0-9]* .*cache: +miss")
add_test(NAME make_world.map_stats.bad_file_fails
  COMMAND $<TARGET_FILE:omnidwa_cli> map-stats ${omnidwa_worlds_dir}/does_not_exist.stl --no-cache)
set_tests_properties(make_world.map_stats.bad_file_fails PROPERTIES WILL_FAIL TRUE)
