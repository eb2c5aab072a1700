# One libFuzzer target per parser (README in this folder); built with -DRLNAV_FUZZ=ON and clang.
foreach(t ascii_map ros_map world config urdf mesh mesh_scene recording checkpoint sweep_spec manifest xacro npy sdf)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE rlnav::run)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${t} PRIVATE RLNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR})
endforeach()
# It builds assimp scenes itself.
find_package(assimp REQUIRED)
target_link_libraries(fuzz_mesh_scene PRIVATE assimp::assimp)
# It turns recordings into frames, as render does.
target_link_libraries(fuzz_recording PRIVATE rlnav::media)
# Sweep specs and manifests are the study library's.
target_link_libraries(fuzz_sweep_spec PRIVATE rlnav::study)
target_link_libraries(fuzz_manifest PRIVATE rlnav::study)
