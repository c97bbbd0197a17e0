# The SLAM stage: the camera poses of a dive from its own images, and how
# far a trajectory lies from the truth.
add_library(hullmap_slam
  evaluation/trajectory_evaluation.cpp)
target_include_directories(hullmap_slam PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hullmap_slam PUBLIC hullmap_dataset hullmap_geometry Eigen3::Eigen)
