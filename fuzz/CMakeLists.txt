# libFuzzer targets for every statebench reader (docs/fuzzing.md). A standalone project: it compiles
# the core sources itself with clang's fuzzer instrumentation, AddressSanitizer and
# UndefinedBehaviorSanitizer, so the main build keeps its compiler and flags.
#
#   cmake -S fuzz -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++
#   cmake --build build-fuzz && fuzz/run.sh build-fuzz 30 2      (or simply: make fuzz)
cmake_minimum_required(VERSION 3.25)
project(statebench_fuzz C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

get_filename_component(STATEBENCH_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_library(CSV_LIBRARY NAMES csv REQUIRED)
find_path(CSV_INCLUDE_DIR NAMES csv.h REQUIRED)
find_package(liblzf REQUIRED)

# Sanitizers stop at the first report (-fno-sanitize-recover) so that libFuzzer keeps the input.
set(FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
set(FUZZ_WARNINGS -Wall -Wextra)

# --- the statebench core, instrumented for coverage -------------------------------------------
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS "${STATEBENCH_ROOT}/core/*.cpp")
add_library(statebench_core_fuzz STATIC ${CORE_SOURCES})
target_include_directories(statebench_core_fuzz PUBLIC ${STATEBENCH_ROOT})
target_include_directories(statebench_core_fuzz SYSTEM PRIVATE ${CSV_INCLUDE_DIR}
                           ${OpenCV_INCLUDE_DIRS})
target_compile_options(statebench_core_fuzz PRIVATE -fsanitize=fuzzer-no-link ${FUZZ_SANITIZERS}
                       ${FUZZ_WARNINGS})
target_link_libraries(statebench_core_fuzz
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog TBB::tbb
          ${CSV_LIBRARY} opencv_core opencv_imgproc opencv_imgcodecs OpenSSL::Crypto
          liblzf::liblzf)

# --- one executable per target: fuzz/fuzz_<name>.cpp -> fuzz_<name> -----------------------------
file(GLOB FUZZ_TARGET_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp")
foreach(source ${FUZZ_TARGET_SOURCES})
  get_filename_component(target ${source} NAME_WE)
  add_executable(${target} ${source})
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer ${FUZZ_SANITIZERS} ${FUZZ_WARNINGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer ${FUZZ_SANITIZERS})
  target_include_directories(${target} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(${target} PRIVATE statebench_core_fuzz opencv_core opencv_imgcodecs)
endforeach()
