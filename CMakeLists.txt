cmake_minimum_required(VERSION 3.25)
# C is needed by the MPI probe that PCL's VTK configuration runs (see DESIGN.md section 3).
project(statebench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(STATEBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(STATEBENCH_BUILD_BENCH "Build the Google Benchmark programs" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer on every statebench target (`make test-asan`).
option(STATEBENCH_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(STATEBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Real data used by the tests; the repository expects shared/ beside it.
set(STATEBENCH_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Folder holding data/real")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs ml)
# PCL's VTK configuration needs the MPI C target (DESIGN.md section 3).
find_package(MPI COMPONENTS C)
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search filters registration)
find_package(Torch REQUIRED)
# oneDNN, the library under LibTorch's CPU convolutions, runs the DAE's inference directly.
find_package(dnnl REQUIRED)
find_package(nanoflann REQUIRED)
find_package(embree 3 REQUIRED)
find_package(Bullet REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# MuJoCo's headers include libqhull_r (DESIGN.md section 3): libqhull-dev is a dependency.
find_package(mujoco 2.2 REQUIRED)
find_package(Ceres 2.1 REQUIRED)
# Header-only Boost.Math: the bracketed root finder of the soft-arm quasistatic model.
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYOBJ REQUIRED IMPORTED_TARGET tinyobjloader)
find_library(CSV_LIBRARY NAMES csv REQUIRED)
find_path(CSV_INCLUDE_DIR NAMES csv.h REQUIRED)
# LZF of PCD's DATA binary_compressed (core/io/pcd.cpp).
find_package(liblzf REQUIRED)

# Our targets build warning-free; third-party headers come in as SYSTEM includes.
function(statebench_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

# Sources of an area: every .cpp under the given folders (one header and one source per idea).
function(statebench_sources out)
  set(files)
  foreach(dir ${ARGN})
    file(GLOB_RECURSE found CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/${dir}/*.cpp")
    list(APPEND files ${found})
  endforeach()
  set(${out} ${files} PARENT_SCOPE)
endfunction()

# --- core: types, geometry, random streams, scenarios, io, metrics, reports --------------------
statebench_sources(CORE_SOURCES core)
add_library(statebench_core STATIC ${CORE_SOURCES})
target_include_directories(statebench_core PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(statebench_core SYSTEM PRIVATE ${CSV_INCLUDE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(statebench_core
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog TBB::tbb
          ${CSV_LIBRARY} opencv_core opencv_imgproc opencv_imgcodecs OpenSSL::Crypto
          liblzf::liblzf)
statebench_warnings(statebench_core)

# --- sim: everything that makes synthetic data --------------------------------------------------
statebench_sources(SIM_SOURCES sim)
add_library(statebench_sim STATIC ${SIM_SOURCES})
target_link_libraries(statebench_sim PUBLIC statebench_core PRIVATE embree TBB::tbb
                      PkgConfig::TINYOBJ ${BULLET_LIBRARIES} mujoco::mujoco)
target_include_directories(statebench_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
statebench_warnings(statebench_sim)

# --- estimators: run on core types only; never link sim (DESIGN.md section 1) -----------------
statebench_sources(ESTIMATOR_SOURCES estimators)
add_library(statebench_estimators STATIC ${ESTIMATOR_SOURCES})
target_link_libraries(statebench_estimators PUBLIC statebench_core
                      PRIVATE nanoflann::nanoflann TBB::tbb ${PCL_LIBRARIES} torch DNNL::dnnl Ceres::ceres
                              Boost::headers opencv_core opencv_imgproc opencv_ml)
# PCL and LibTorch headers stay inside the estimator sources that need them (compile time).
target_include_directories(statebench_estimators SYSTEM PRIVATE ${PCL_INCLUDE_DIRS}
                           ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(statebench_estimators PRIVATE ${PCL_DEFINITIONS})
statebench_warnings(statebench_estimators)

# --- tools: the CLI and the runners that join sim, estimators and metrics ----------------------
statebench_sources(TOOL_SOURCES tools)
list(FILTER TOOL_SOURCES EXCLUDE REGEX ".*/tools/main\\.cpp$")
add_library(statebench_tools STATIC ${TOOL_SOURCES})
target_link_libraries(statebench_tools
  PUBLIC statebench_sim statebench_estimators statebench_core
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt spdlog::spdlog
          OpenSSL::Crypto TBB::tbb)
target_include_directories(statebench_tools SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_compile_definitions(statebench_tools PRIVATE
  STATEBENCH_VERSION="${PROJECT_VERSION}"
  STATEBENCH_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
statebench_warnings(statebench_tools)

add_executable(statebench tools/main.cpp)
target_link_libraries(statebench PRIVATE statebench_tools)
statebench_warnings(statebench)

# The rule of the house, checked on the target graph at configure time.
foreach(area statebench_core statebench_estimators)
  get_target_property(libs ${area} LINK_LIBRARIES)
  foreach(forbidden statebench_sim statebench_tools)
    if(forbidden IN_LIST libs)
      message(FATAL_ERROR "${area} links ${forbidden}: estimators and core never see the simulator")
    endif()
  endforeach()
endforeach()

if(STATEBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STATEBENCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
