# Tests mirror the source folders. Each test file is its own executable so
# that a failure points at one concern and ctest can run them in parallel.
include(GoogleTest)

function(hullmap_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

hullmap_test(test_lens libs/camera/lens_test.cpp hullmap_camera Ceres::ceres)
hullmap_test(test_plane_of_incidence libs/camera/plane_of_incidence_test.cpp hullmap_camera)
hullmap_test(test_refractive_camera libs/camera/refractive_camera_test.cpp hullmap_camera)
hullmap_test(test_refractive_derivatives libs/camera/refractive_derivatives_test.cpp hullmap_camera Ceres::ceres)
hullmap_test(test_perspective_approximation libs/camera/perspective_approximation_test.cpp hullmap_camera)
hullmap_test(test_magnification libs/camera/magnification_test.cpp hullmap_camera)
hullmap_test(test_batch_projection libs/camera/batch_projection_test.cpp hullmap_camera)
hullmap_test(test_triangulation libs/stereo/triangulation_test.cpp hullmap_rig)
hullmap_test(test_rig_file libs/rig/rig_file_test.cpp hullmap_rig)
hullmap_test(test_opencv_calibration libs/rig/opencv_calibration_test.cpp hullmap_rig opencv_core)
hullmap_test(test_atomic_file libs/core/atomic_file_test.cpp hullmap_core)
hullmap_test(test_staging_folder libs/core/staging_folder_test.cpp hullmap_core)
hullmap_test(test_seawater libs/optics/seawater_test.cpp hullmap_optics)
hullmap_test(test_pressure libs/optics/pressure_test.cpp hullmap_optics)
hullmap_test(test_air libs/optics/air_test.cpp hullmap_optics)
hullmap_test(test_materials libs/optics/materials_test.cpp hullmap_optics)
hullmap_test(test_environment libs/optics/environment_test.cpp hullmap_environment)
hullmap_test(test_dive libs/dataset/dive_test.cpp hullmap_dataset)
hullmap_test(test_dive_check libs/dataset/dive_check_test.cpp hullmap_dataset opencv_imgcodecs)
hullmap_test(test_hull_form libs/simulator/hull_form_test.cpp hullmap_simulator)
hullmap_test(test_survey libs/simulator/survey_test.cpp hullmap_simulator)
hullmap_test(test_hull_scene libs/simulator/hull_scene_test.cpp hullmap_simulator)
hullmap_test(test_hull_mesh libs/simulator/hull_mesh_test.cpp hullmap_simulator)
hullmap_test(test_image_encoding libs/simulator/image_encoding_test.cpp hullmap_simulator)
hullmap_test(test_renderer libs/simulator/renderer_test.cpp hullmap_simulator hullmap_rig OpenMP::OpenMP_CXX)
hullmap_test(test_jerlov_water libs/simulator/jerlov_water_test.cpp hullmap_simulator)
hullmap_test(test_simulate libs/simulator/simulate_test.cpp hullmap_simulator opencv_imgcodecs)
hullmap_test(test_calibration_board libs/simulator/calibration_board_test.cpp hullmap_simulator opencv_calib3d opencv_imgproc opencv_imgcodecs)
hullmap_test(test_trajectory libs/dataset/trajectory_test.cpp hullmap_dataset)
hullmap_test(test_cli cli/cli_test.cpp hullmap_commands)

# The command-line program end to end: exit codes and messages.
add_test(NAME cli_end_to_end
         COMMAND ${CMAKE_COMMAND} -E env HULLMAP=$<TARGET_FILE:hullmap>
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/end_to_end_test.sh)

add_executable(bench_projection benchmarks/projection_benchmark.cpp)
target_link_libraries(bench_projection PRIVATE hullmap_camera hullmap_rig benchmark::benchmark)
