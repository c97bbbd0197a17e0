# The hullmap program. Command code lives in a library so that tests can
# call it without spawning processes; main.cpp only dispatches.
add_library(hullmap_commands
  camera_commands.cpp
  camera_report.cpp
  heat_map.cpp
  image_statistics.cpp
  environment_spec.cpp
  optics_commands.cpp
  chromatic_aberration.cpp
  sensitivity.cpp
  bench_projection.cpp
  bench_render.cpp
  bench_stereo.cpp
  bench_mesh.cpp
  child_process.cpp
  rig_commands.cpp
  dive_commands.cpp
  simulate_command.cpp
  calibrate_commands.cpp
  calibration_report.cpp
  stereo_commands.cpp
  stereo_dive.cpp
  fuse_command.cpp
  points_command.cpp
  mesh_command.cpp
  restore_command.cpp
  gltf_command.cpp
  texture_command.cpp
  coverage_command.cpp
  review_command.cpp
  review_ratings.cpp
  eval_mesh_command.cpp
  eval_texture_command.cpp
  eval_poses_command.cpp
  eval_coverage_command.cpp
  slam_command.cpp
  slam_tracking.cpp
  bench_slam.cpp
  number_checks.cpp
  eval_commands.cpp
  depth_errors.cpp
  exit_codes.cpp
  process_memory.cpp)
target_include_directories(hullmap_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hullmap_commands
  PUBLIC hullmap_rig hullmap_dataset hullmap_simulator hullmap_calibration hullmap_mapping hullmap_fusion hullmap_meshing hullmap_restoration hullmap_texturing hullmap_coverage hullmap_slam CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX opencv_imgproc)

# review copies its page (cli/review) and three.js (npm, installed by
# scripts/install-dependencies.sh) from the source tree.
set_property(SOURCE review_command.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  HULLMAP_REVIEW_PAGE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/review"
  HULLMAP_THREE_DIR="${PROJECT_SOURCE_DIR}/scripts/review-page/node_modules/three")
# bench mesh runs the Open3D peer script from the source tree.
set_property(SOURCE bench_mesh.cpp APPEND PROPERTY COMPILE_DEFINITIONS HULLMAP_PEERS_DIR="${PROJECT_SOURCE_DIR}/scripts/peers")

add_executable(hullmap main.cpp)
target_link_libraries(hullmap PRIVATE hullmap_commands)
set_target_properties(hullmap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
