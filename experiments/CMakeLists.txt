# experiments/ in five libraries with a one-way order (docs/architecture.md):
#   run    one run, one folder (no GL, no child processes)
#   study  many runs: sweeps on a local process pool or Slurm            -> run
#   media  films of recorded episodes (the only one that links rendering) -> run, render
#   paper  the paper's comparison as a suite                             -> study, media
#   export the policy as ONNX, the observation's spec                    -> run
# tests/tools/layering_test.cpp fails when an include points the other way.
add_custom_target(rlnav_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/rlnav_git_revision.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/rlnav_git_revision.hpp
  COMMENT "git revision")

add_library(rlnav_run STATIC
  run/config.cpp run/results.cpp run/metrics.cpp run/run_dir.cpp run/episode.cpp run/make.cpp run/planner.cpp run/loop_state.cpp
  run/trainer.cpp run/checkpoint.cpp run/progress.cpp run/stats.cpp run/recording.cpp run/soak.cpp run/report_json.cpp)
add_library(rlnav::run ALIAS rlnav_run)
add_dependencies(rlnav_run rlnav_git_revision)
target_include_directories(rlnav_run PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rlnav_run PUBLIC rlnav::sim rlnav::agent nlohmann_json::nlohmann_json)

# The policy outside the simulator: ONNX export (Debian's libonnx-dev and protobuf).
add_library(rlnav_export STATIC export/policy_export.cpp export/mcap.cpp export/episode_mcap.cpp)
add_library(rlnav::export ALIAS rlnav_export)
target_link_libraries(rlnav_export PUBLIC rlnav::run PRIVATE onnx onnx_proto protobuf::libprotobuf)

add_library(rlnav_study STATIC
  study/jobs.cpp study/spec.cpp study/manifest.cpp study/sweep.cpp study/slurm.cpp study/summary.cpp study/plot_runs.cpp)
add_library(rlnav::study ALIAS rlnav_study)
target_link_libraries(rlnav_study PUBLIC rlnav::run)

if(RLNAV_RENDER)
  add_library(rlnav_media STATIC media/frames.cpp media/film.cpp)
  add_library(rlnav::media ALIAS rlnav_media)
  target_link_libraries(rlnav_media PUBLIC rlnav::run rlnav::render)

  add_library(rlnav_paper STATIC paper/comparison.cpp paper/reproduce_grid.cpp paper/reproduce_physics.cpp paper/reproduce_robustness.cpp
              paper/reproduce_generalization.cpp paper/study_eval.cpp)
  add_library(rlnav::paper ALIAS rlnav_paper)
  target_link_libraries(rlnav_paper PUBLIC rlnav::study rlnav::media)
endif()
