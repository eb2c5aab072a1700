# Bottom layer: randomness, errors and files, shared by agent/ and sim/ (no Eigen, no sim types).
add_library(rlnav_core STATIC rng.cpp fs.cpp serial.cpp text.cpp)
add_library(rlnav::core ALIAS rlnav_core)
target_include_directories(rlnav_core PUBLIC ${PROJECT_SOURCE_DIR})
