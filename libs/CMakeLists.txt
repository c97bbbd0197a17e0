# The shared core. One library per concern; headers are included as
# "folder/file.h" from libs/.

add_library(hullmap_core core/atomic_file.cpp core/csv.cpp core/json_field.cpp core/progress.cpp
  core/staging_folder.cpp core/output_check.cpp core/huge_pages.cpp core/reproducible_heap.cpp
  core/neighbour_grid.cpp)
target_include_directories(hullmap_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hullmap_core PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX)

add_library(hullmap_camera
  camera/camera_model.cpp
  camera/flat_port.cpp
  camera/lens.cpp
  camera/magnification.cpp
  camera/plane_of_incidence.cpp
  camera/refractive_camera.cpp
  camera/perspective_approximation.cpp
  camera/batch_projection.cpp
  camera/gauss_newton_projection.cpp
  camera/media_groups.cpp
  camera/pixel_rays.cpp
  camera/paraxial_viewpoint.cpp)
target_link_libraries(hullmap_camera
  PUBLIC hullmap_core Eigen3::Eigen
  PRIVATE Ceres::ceres OpenMP::OpenMP_CXX)

# Stereo: triangulation, pseudo-rectification and its epipolar curves.
add_library(hullmap_stereo
  stereo/triangulation.cpp
  stereo/pseudo_rectification.cpp
  stereo/epipolar_curves.cpp
  stereo/covisibility.cpp
  stereo/perspective_rig.cpp)
target_link_libraries(hullmap_stereo PUBLIC hullmap_camera opencv_core PRIVATE OpenMP::OpenMP_CXX)

add_library(hullmap_rig
  rig/rig_file.cpp
  rig/optics_json.cpp
  rig/opencv_calibration.cpp
  rig/default_rig.cpp)
target_link_libraries(hullmap_rig
  PUBLIC hullmap_stereo hullmap_environment
  PRIVATE nlohmann_json::nlohmann_json opencv_core)

# Refractive indices from the environment: seawater, housing air, port materials.
add_library(hullmap_optics
  optics/validity.cpp
  optics/seawater.cpp
  optics/pressure.cpp
  optics/air.cpp
  optics/materials.cpp)
target_link_libraries(hullmap_optics PUBLIC hullmap_core)

# The bridge from the environment to the camera model's media, per frame
# (CTD logs) and per channel (dominant wavelengths).
add_library(hullmap_environment
  optics/environment.cpp
  optics/ctd_log.cpp
  optics/dominant_wavelength.cpp)
target_link_libraries(hullmap_environment PUBLIC hullmap_optics hullmap_camera)

# Dive folders: the on-disk input of every stage.
add_library(hullmap_dataset
  dataset/dive.cpp
  dataset/trajectory.cpp
  dataset/image_file.cpp
  dataset/png_codec.cpp
  dataset/jpeg_codec.cpp
  dataset/tiff_codec.cpp
  dataset/dive_check.cpp
  dataset/dive_init.cpp
  dataset/loaded_dive.cpp
  dataset/depth_map_file.cpp
  dataset/ply_file.cpp
  dataset/fused_cloud.cpp
  dataset/triangle_mesh.cpp
  dataset/frame_poses.cpp
  dataset/frame_list.cpp)
target_link_libraries(hullmap_dataset PUBLIC hullmap_rig opencv_core PRIVATE opencv_imgproc PNG::PNG JPEG::JPEG TIFF::TIFF)

# Geometry: where rays meet meshes, the rigid motion between point sets, the
# views of a dive and which faces of a mesh each sees (for texturing and
# coverage alike).
add_library(hullmap_geometry geometry/mesh_ray_caster.cpp geometry/rigid_alignment.cpp geometry/frame_views.cpp
  geometry/face_visibility.cpp)
target_link_libraries(hullmap_geometry PUBLIC hullmap_dataset Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX)

# Image restoration: chromatic aberration and the port's distortion undone
# with the surface each pixel sees.
add_library(hullmap_restoration
  restoration/surface_in_view.cpp
  restoration/image_restoration.cpp
  restoration/dive_restoration.cpp)
target_link_libraries(hullmap_restoration
  PUBLIC hullmap_geometry hullmap_dataset opencv_core
  PRIVATE nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)

# Calibration: board detection, the lens in air, the port under water.
add_library(hullmap_calibration
  calibration/board.cpp
  calibration/aruco_dictionary.cpp
  calibration/board_face.cpp
  calibration/board_detection.cpp
  calibration/air_calibration.cpp
  calibration/stereo_refinement.cpp
  calibration/port_calibration.cpp
  calibration/perspective_comparison.cpp
  calibration/wavelength_calibration.cpp)
target_link_libraries(hullmap_calibration
  PUBLIC hullmap_rig hullmap_stereo opencv_core
  PRIVATE hullmap_dataset Ceres::ceres opencv_aruco opencv_calib3d opencv_imgproc OpenMP::OpenMP_CXX)

# The dive simulator: hull, survey and image formation, for ground truth.
add_library(hullmap_simulator
  simulator/hull_form.cpp
  simulator/hull_structure.cpp
  simulator/hull_condition.cpp
  simulator/paint_film.cpp
  simulator/paint_damage.cpp
  simulator/fouling.cpp
  simulator/hull_appearance.cpp
  simulator/scene.cpp
  simulator/surface_atlas.cpp
  simulator/bilge_keel.cpp
  simulator/flat_relief_march.cpp
  simulator/flat_relief_march_lanes.cpp
  simulator/hull_scene.cpp
  simulator/survey.cpp
  simulator/depth_render.cpp
  simulator/marine_snow.cpp
  simulator/renderer.cpp
  simulator/image_encoding.cpp
  simulator/hull_mesh.cpp
  simulator/calibration_board.cpp
  simulator/calibration_set.cpp
  simulator/jerlov_water.cpp
  simulator/hull_dive_plan.cpp
  simulator/simulate.cpp)
target_link_libraries(hullmap_simulator
  PUBLIC hullmap_dataset hullmap_stereo hullmap_calibration opencv_core
  PRIVATE OpenMP::OpenMP_CXX)
