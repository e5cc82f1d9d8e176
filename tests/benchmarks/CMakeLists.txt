# Smoother benchmarks (CANYON_BUILD_BENCHMARKS): Google Benchmark programs and the summary command
# canyon-bench-smoother, which times the incremental smoother (both paths), the reference re-solve
# and a Ceres 2.1 sliding-window re-solve of the same FGO-TC problem. Ceres is only the peer here:
# nothing in solver/ uses it. CI runs `canyon-bench-smoother --quick` as a smoke test.
if(NOT CANYON_BUILD_BENCHMARKS)
  return()
endif()
if(NOT TARGET canyon_sim)
  message(STATUS "benchmarks: skipped, the simulator (canyon_sim) is not built")
  return()
endif()
find_package(benchmark QUIET)
find_package(Ceres QUIET)
if(NOT benchmark_FOUND OR NOT Ceres_FOUND)
  message(STATUS "benchmarks: skipped, Google Benchmark or Ceres not found")
  return()
endif()

add_library(canyon_bench_support STATIC
  tc_problem.cpp bench_scenario.cpp ceres_window_smoother.cpp smoother_runs.cpp strapdown_runs.cpp)
target_link_libraries(canyon_bench_support PUBLIC canyon::evaluation canyon_sim Ceres::ceres)
target_compile_definitions(canyon_bench_support PRIVATE CANYON_SOURCE_DIR="${CANYON_SOURCE_DIR}")
# The Schur marginal of the incremental smoother gives the Ceres peer the identical prior.
target_include_directories(canyon_bench_support PUBLIC ${CANYON_SOURCE_DIR})

add_executable(canyon_smoother_benchmarks smoother_benchmarks.cpp)
target_link_libraries(canyon_smoother_benchmarks PRIVATE canyon_bench_support benchmark::benchmark)

add_executable(canyon-bench-smoother bench_smoother_main.cpp)
target_link_libraries(canyon-bench-smoother PRIVATE canyon_bench_support CLI11::CLI11)

if(CANYON_BUILD_TESTS)
  # A hang guard, not a figure: on a loaded 2-core machine the quick run took over 120 s.
  add_test(NAME canyon_bench_smoother_quick COMMAND canyon-bench-smoother --quick)
  set_tests_properties(canyon_bench_smoother_quick PROPERTIES TIMEOUT 400 LABELS benchmark)
endif()
