# Learners on plain vectors: Eigen only, no sim header.
add_library(rlnav_agent STATIC explore.cpp tabular.cpp nn.cpp replay.cpp ddpg.cpp)
add_library(rlnav::agent ALIAS rlnav_agent)
target_link_libraries(rlnav_agent PUBLIC rlnav::core Eigen3::Eigen)
