find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per area; each test file is NAME_test.cpp beside the others of its area.
function(statebench_test_program name dir)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp")
  add_executable(${name} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_paths.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    STATEBENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    STATEBENCH_SHARED_DIR="${STATEBENCH_SHARED_DIR}"
    STATEBENCH_EXE="$<TARGET_FILE:statebench>")
  statebench_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
    PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
endfunction()

statebench_test_program(statebench_core_tests core statebench_core nlohmann_json::nlohmann_json
                        yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(statebench_core_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
statebench_test_program(statebench_sim_tests sim statebench_sim)
statebench_test_program(statebench_estimator_tests estimators statebench_estimators)
# estimators/pcl_pcd_io_test.cpp checks our PCD reader and writer against PCL's io.
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
target_include_directories(statebench_estimator_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(statebench_estimator_tests PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(statebench_estimator_tests PRIVATE ${PCL_IO_LIBRARIES}
                      ${PCL_COMMON_LIBRARIES})
statebench_test_program(statebench_tool_tests tools statebench_tools nlohmann_json::nlohmann_json
                        yaml-cpp)

# gcc 12 warns falsely of a maybe-uninitialized value inside libstdc++'s <regex> under the
# sanitizers (its manual advises against -Werror with them): off for the files that use std::regex.
if(STATEBENCH_SANITIZE)
  set_source_files_properties(core/architecture_test.cpp tools/scaling_docs_test.cpp
                              PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

# Every scenario in scenarios/ci/ is a gate: `statebench run` exits 1 when one of its gates fails.
file(GLOB ci_scenarios CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/scenarios/ci/*.yaml")
foreach(scenario ${ci_scenarios})
  get_filename_component(stem ${scenario} NAME_WE)
  add_test(NAME scenario.ci.${stem}
           COMMAND statebench run ${scenario} --out ${CMAKE_BINARY_DIR}/ci-runs)
endforeach()

# The end-to-end tests call the CLI (the core tests run it on bad reader input).
add_dependencies(statebench_tool_tests statebench)
add_dependencies(statebench_core_tests statebench)
