find_package(benchmark REQUIRED)
# Google Benchmark executables (build/bin/omnidwa_bench_*). Speed is measured here and by
# `omnidwa bench`, as ratios side by side in one run, never in tests.
if(TARGET omnidwa::experiments)
  add_executable(omnidwa_bench_planner bench_planner.cpp)
  target_link_libraries(omnidwa_bench_planner PRIVATE omnidwa::core omnidwa::experiments benchmark::benchmark)
  add_executable(omnidwa_bench_sim bench_sim.cpp)
  target_link_libraries(omnidwa_bench_sim PRIVATE omnidwa::core omnidwa::io omnidwa::sim benchmark::benchmark)
  add_executable(omnidwa_bench_global bench_global.cpp)  # issue 14: planner, budget, path length
  target_link_libraries(omnidwa_bench_global PRIVATE omnidwa::core omnidwa::io omnidwa::global omnidwa::sim benchmark::benchmark)
  target_compile_definitions(omnidwa_bench_global PRIVATE OMNIDWA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
