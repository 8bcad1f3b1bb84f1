# libFuzzer targets (OMNIDWA_FUZZ=ON; clang only; scripts/fuzz.sh builds them in build-fuzz/).
# Every library is compiled with -fsanitize=fuzzer-no-link (coverage) plus ASan + UBSan (the
# root CMakeLists adds those flags when OMNIDWA_FUZZ is on); each target links libFuzzer.
function(omnidwa_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE OMNIDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

omnidwa_fuzz_target(fuzz_mesh_loader omnidwa::io)
omnidwa_fuzz_target(fuzz_vehicle_yaml omnidwa::io)
omnidwa_fuzz_target(fuzz_cloud_threat omnidwa::core)
if(OMNIDWA_BUILD_SIM)
  omnidwa_fuzz_target(fuzz_scenario_yaml omnidwa::sim)
  omnidwa_fuzz_target(fuzz_sweep_json omnidwa::experiments)
endif()
