add_executable(rlnav rlnav/main.cpp rlnav/commands.cpp)
target_link_libraries(rlnav PRIVATE rlnav::experiments CLI11::CLI11)
target_compile_definitions(rlnav PRIVATE RLNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(RLNAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(rlnav_bench bench/bench_main.cpp)
  target_link_libraries(rlnav_bench PRIVATE rlnav::experiments benchmark::benchmark)
  target_compile_definitions(rlnav_bench PRIVATE RLNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(RLNAV_BUILD_PYTHON)
  add_subdirectory(python)
endif()
