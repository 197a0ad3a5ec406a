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

# The PCL baselines (SOR, voxel grid, pcl-icp, pcl-gicp) on a real KITTI pair (issue 4).
statebench_bench(statebench_pcl_bench pcl_bench.cpp)
target_link_libraries(statebench_pcl_bench PRIVATE statebench_estimators statebench_core)

# The ICP family on a real KITTI pair (estimators/lidar/registration, issue 4 "Targets: Speed").
statebench_bench(statebench_registration_bench registration_bench.cpp)
target_link_libraries(statebench_registration_bench PRIVATE statebench_estimators statebench_tools)
target_compile_definitions(statebench_registration_bench PRIVATE
                           STATEBENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# DAE inference, seed network against the light one, on a 600x600 projection (issue 4).
statebench_bench(statebench_dae_bench dae_bench.cpp)
target_link_libraries(statebench_dae_bench PRIVATE statebench_estimators)

# The staged soft-arm simulator: real-time factor of the 3-segment arm and calibration-sweep
# generation on 2 threads (sim/softarm, issue 5 "Targets: Speed").
add_executable(statebench_softarm_bench softarm_bench.cpp)
target_link_libraries(statebench_softarm_bench PRIVATE statebench_sim statebench_estimators
                      mujoco::mujoco TBB::tbb benchmark::benchmark_main)
target_compile_definitions(statebench_softarm_bench PRIVATE STATEBENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
statebench_warnings(statebench_softarm_bench)

# The forward-looking sonar renderer: frames per second for 256 beams x 1000 bins with multipath on
# 2 threads (sim/sonar, issue 6 "Targets: Speed").
add_executable(statebench_sonar_bench sonar_bench.cpp)
target_link_libraries(statebench_sonar_bench PRIVATE statebench_sim TBB::tbb benchmark::benchmark_main)
target_compile_definitions(statebench_sonar_bench PRIVATE STATEBENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
statebench_warnings(statebench_sonar_bench)

# One ASFM solve with 5 frames and 6 landmarks, and the frame proposer (estimators/sonar).
statebench_bench(statebench_asfm_bench asfm_bench.cpp)
target_link_libraries(statebench_asfm_bench PRIVATE statebench_estimators)

# The sonar frame scorers, milliseconds per frame on 2 threads (estimators/sonar).
statebench_bench(statebench_sonar_scorer_bench sonar_scorer_bench.cpp)
target_link_libraries(statebench_sonar_scorer_bench PRIVATE statebench_estimators)
