add_library(rlnav_sim STATIC
  world/yaml_reader.cpp world/grid_map.cpp world/world.cpp
  plan/astar.cpp
  env/obstacle_track.cpp env/grid_env.cpp)
add_library(rlnav::sim ALIAS rlnav_sim)
target_link_libraries(rlnav_sim PUBLIC rlnav::core yaml-cpp)
