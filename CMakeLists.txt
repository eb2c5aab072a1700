cmake_minimum_required(VERSION 3.25)
project(rlnav LANGUAGES CXX VERSION 0.1.0)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(RLNAV_WERROR "Treat warnings as errors" OFF)
option(RLNAV_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
# x86-64-v3 (AVX2 + FMA) makes the networks' GEMMs several times faster. Results stay
# byte-identical for the same binary; turn it off for binaries that must run on older CPUs.
# (Not -march=native: GCC 12 warns falsely inside Eigen's AVX-512 kernels.)
set(_rlnav_avx2 OFF)
if(EXISTS /proc/cpuinfo)
  file(READ /proc/cpuinfo _cpuinfo)
  if(_cpuinfo MATCHES " avx2 " AND _cpuinfo MATCHES " fma ")
    set(_rlnav_avx2 ON)
  endif()
endif()
option(RLNAV_AVX2 "Build for x86-64-v3 (AVX2, FMA)" ${_rlnav_avx2})
option(RLNAV_BUILD_TESTS "Build the unit tests" ON)
option(RLNAV_BUILD_BENCH "Build rlnav_bench" ON)
option(RLNAV_BUILD_PYTHON "Build the Python module rlnav (pybind11)" ON)
# Off-screen rendering (OSMesa): videos, `rlnav render`, `rlnav reproduce` and the benchmarks of
# frames. OFF builds `rlnav run`, `eval`, `sweep` (both backends) on a machine without libOSMesa.
option(RLNAV_RENDER "Build rendering (OSMesa): films, rlnav render and reproduce" ON)
# libFuzzer targets for every parser (tests/fuzz/): clang only, with ASan and UBSan.
option(RLNAV_FUZZ "Build the libFuzzer targets (needs clang; implies RLNAV_SANITIZE)" OFF)
if(RLNAV_BUILD_PYTHON)
  # The extension links the static libraries, so they are position independent.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  # Debian's interpreter, whose numpy and pytest the install script provides, unless told
  # otherwise: these machines have other python3s earlier on PATH.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
endif()

# Release keeps asserts: invariants are checked in every build (see README, "Checks").
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(RLNAV_WERROR)
  add_compile_options(-Werror)
endif()
if(RLNAV_AVX2)
  add_compile_options(-march=x86-64-v3)
  add_compile_definitions(RLNAV_X86_64_V3=1)  # the golden results are for this build
endif()
# Eigen's matrix products choose their blocking from the cache sizes read from the CPU at run
# time, and the blocking decides the order of the sums: results would depend on the machine.
# Fixed block sizes make them depend only on the source and the flags (README, "Determinism").
add_compile_definitions(EIGEN_TEST_SPECIFIC_BLOCKING_SIZES=1 EIGEN_TEST_SPECIFIC_BLOCKING_SIZE_K=256
                        EIGEN_TEST_SPECIFIC_BLOCKING_SIZE_M=144 EIGEN_TEST_SPECIFIC_BLOCKING_SIZE_N=512)
if(RLNAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RLNAV_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  set(RLNAV_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(RLNAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
# Policy export (experiments/export): Debian's libonnx-dev and protobuf.
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED)

# The build tree's share/rlnav points at the source tree's shipped files, where an installed
# rlnav finds them beside itself (core/fs.hpp, data_file).
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/rlnav)
foreach(_d experiments tools worlds robots)
  if(NOT EXISTS ${CMAKE_BINARY_DIR}/share/rlnav/${_d})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${_d} ${CMAKE_BINARY_DIR}/share/rlnav/${_d} SYMBOLIC)
  endif()
endforeach()
install(DIRECTORY experiments/ DESTINATION share/rlnav/experiments FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY worlds/ DESTINATION share/rlnav/worlds)
install(DIRECTORY robots/ DESTINATION share/rlnav/robots)
install(FILES tools/plot_sweep.py tools/plot_physics.py tools/plot_runs.py tools/plot_robustness.py tools/plot_generalization.py
        DESTINATION share/rlnav/tools)

add_subdirectory(core)
add_subdirectory(agent)
add_subdirectory(sim)
add_subdirectory(experiments)
add_subdirectory(tools)

if(RLNAV_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(RLNAV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
