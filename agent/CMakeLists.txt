# Learners on plain vectors: Eigen only, no sim header.
add_library(rlnav_agent STATIC explore.cpp tabular.cpp nn.cpp replay.cpp ddpg.cpp)
add_library(rlnav::agent ALIAS rlnav_agent)
target_link_libraries(rlnav_agent PUBLIC rlnav::core Eigen3::Eigen)
# Lets tests forbid heap allocation inside Eigen (Eigen::internal::set_is_malloc_allowed); the
# check is one branch per Eigen allocation and is active only where eigen_assert is (no NDEBUG).
target_compile_definitions(rlnav_agent PUBLIC EIGEN_RUNTIME_NO_MALLOC)
