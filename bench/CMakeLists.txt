find_package(benchmark REQUIRED)

# One program per area; each reads the real data beside the repository like the tests do.
function(statebench_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE statebench_core benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE STATEBENCH_SHARED_DIR="${STATEBENCH_SHARED_DIR}")
  statebench_warnings(${name})
endfunction()

statebench_bench(statebench_core_bench core_bench.cpp)

# The LIDAR sweep against bare Embree on the same rays (sim/lidar, issue 3 "Performance").
add_executable(statebench_lidar_bench lidar_bench.cpp)
target_link_libraries(statebench_lidar_bench PRIVATE statebench_sim TBB::tbb
                      benchmark::benchmark_main)
target_compile_definitions(statebench_lidar_bench PRIVATE STATEBENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
statebench_warnings(statebench_lidar_bench)

statebench_bench(statebench_world_bench world_bench.cpp)
target_link_libraries(statebench_world_bench PRIVATE statebench_sim)
