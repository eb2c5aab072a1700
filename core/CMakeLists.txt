# Bottom layer: randomness, errors and files, shared by agent/ and sim/ (no Eigen, no sim types).
find_package(Threads REQUIRED)
add_library(rlnav_core STATIC rng.cpp fs.cpp serial.cpp text.cpp thread_pool.cpp)
add_library(rlnav::core ALIAS rlnav_core)
target_include_directories(rlnav_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rlnav_core PUBLIC Threads::Threads)
