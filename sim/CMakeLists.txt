add_library(rlnav_sim STATIC
  world/yaml_reader.cpp world/grid_map.cpp world/world.cpp
  plan/astar.cpp
  env/obstacle_track.cpp env/grid_env.cpp
  robot/mesh.cpp robot/robot_model.cpp
  physics/wall_boxes.cpp physics/diff_drive.cpp)
add_library(rlnav::sim ALIAS rlnav_sim)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
target_link_libraries(rlnav_sim PUBLIC rlnav::core yaml-cpp Eigen3::Eigen PRIVATE urdfdom::urdfdom_model assimp::assimp)
