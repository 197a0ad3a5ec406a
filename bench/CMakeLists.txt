find_package(benchmark REQUIRED)

# One program per area; each reads the real data beside the repository like the tests do.
function(statebench_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE statebench_core benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE STATEBENCH_SHARED_DIR="${STATEBENCH_SHARED_DIR}")
  statebench_warnings(${name})
endfunction()

statebench_bench(statebench_core_bench core_bench.cpp)
