# The SLAM stage: the camera poses of a dive from its own images, and how
# far a trajectory lies from the truth.
add_library(hullmap_slam
  features/stereo_features.cpp
  odometry/patch_alignment.cpp
  odometry/image_shift.cpp
  odometry/motion_estimation.cpp
  odometry/visual_odometry.cpp
  odometry/lost_frames.cpp
  backend/local_bundle_adjustment.cpp
  backend/keyframe_window.cpp
  backend/loop_detection.cpp
  backend/pose_graph.cpp
  backend/loop_closure.cpp
  backend/global_bundle_adjustment.cpp
  backend/ekf_slam.cpp
  evaluation/trajectory_evaluation.cpp)
target_include_directories(hullmap_slam PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hullmap_slam
  PUBLIC hullmap_dataset hullmap_geometry hullmap_rig opencv_core Eigen3::Eigen
  PRIVATE Ceres::ceres opencv_imgproc opencv_features2d OpenMP::OpenMP_CXX)
