add_library(rlnav_sim STATIC
  world/yaml_reader.cpp world/grid_map.cpp world/world.cpp world/npy.cpp world/sdf.cpp
  plan/any_angle.cpp plan/astar.cpp plan/geodesic.cpp plan/costmap.cpp
  control/pure_pursuit.cpp control/dwa.cpp
  gen/generate.cpp gen/difficulty.cpp gen/barn.cpp gen/mix.cpp
  env/obstacle_track.cpp env/checked_env.cpp env/grid_task.cpp env/grid_env.cpp env/nav_task.cpp env/safety_filter.cpp env/robot_env.cpp env/randomize.cpp env/feasibility.cpp
  robot/mesh.cpp robot/robot_model.cpp robot/footprint.cpp robot/urdf_text.cpp
  physics/wall_boxes.cpp physics/diff_drive.cpp physics/robot_bodies.cpp physics/obstacle_path.cpp
  physics/physics_sim.cpp
  sensors/raycast.cpp sensors/sensors.cpp
  fusion/ekf.cpp fusion/state_vector.cpp fusion/pipeline.cpp fusion/scan_match.cpp
  fusion/mount_yaw.cpp)
add_library(rlnav::sim ALIAS rlnav_sim)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)

# Bullet's double-precision build (Debian ships both): sensor geometry to well under a millimetre
# across a map of hundreds of metres. Only physics_sim.cpp includes Bullet.
find_path(BULLET_INCLUDE_DIR btBulletDynamicsCommon.h PATH_SUFFIXES bullet REQUIRED)
foreach(_lib BulletDynamics BulletCollision LinearMath)
  find_library(RLNAV_${_lib}_LIB ${_lib}-float64 REQUIRED)
  list(APPEND RLNAV_BULLET_LIBS ${RLNAV_${_lib}_LIB})
endforeach()
target_include_directories(rlnav_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIR})
target_compile_definitions(rlnav_sim PRIVATE BT_USE_DOUBLE_PRECISION)

target_link_libraries(rlnav_sim PUBLIC rlnav::core yaml-cpp Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model assimp::assimp ${RLNAV_BULLET_LIBS})

# Off-screen rendering: a separate library so the simulation itself never needs OpenGL.
if(RLNAV_RENDER)
  find_package(PNG REQUIRED)
  find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
  find_library(OSMESA_LIB OSMesa REQUIRED)
  add_library(rlnav_render STATIC
    render/image.cpp render/text.cpp render/scene.cpp render/gl_context.cpp render/renderer.cpp render/video.cpp)
  add_library(rlnav::render ALIAS rlnav_render)
  target_include_directories(rlnav_render SYSTEM PRIVATE ${OSMESA_INCLUDE_DIR})
  target_link_libraries(rlnav_render PUBLIC rlnav::sim PRIVATE PNG::PNG ${OSMESA_LIB})
endif()
