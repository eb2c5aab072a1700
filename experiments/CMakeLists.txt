add_custom_target(rlnav_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/rlnav_git_revision.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/rlnav_git_revision.hpp
  COMMENT "git revision")

add_library(rlnav_experiments STATIC config.cpp metrics.cpp checkpoint.cpp run.cpp progress.cpp reproduce.cpp reproduce_physics.cpp stats.cpp
  recording.cpp film.cpp sweep.cpp soak.cpp)
add_library(rlnav::experiments ALIAS rlnav_experiments)
add_dependencies(rlnav_experiments rlnav_git_revision)
target_include_directories(rlnav_experiments PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rlnav_experiments PUBLIC rlnav::sim rlnav::render rlnav::agent nlohmann_json::nlohmann_json)
target_compile_definitions(rlnav_experiments PRIVATE RLNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
