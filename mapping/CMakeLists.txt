# The mapping stage: dense refractive stereo, depth-map fusion and coverage.
add_library(hullmap_mapping
  dense_stereo/census.cpp
  dense_stereo/semi_global_matching.cpp
  dense_stereo/search_bounds.cpp
  dense_stereo/subpixel_refinement.cpp
  dense_stereo/refractive_stereo.cpp)
target_include_directories(hullmap_mapping PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hullmap_mapping
  PUBLIC hullmap_stereo opencv_core
  PRIVATE hullmap_dataset
  PRIVATE opencv_calib3d opencv_imgproc OpenMP::OpenMP_CXX)
# The census costs are Hamming distances: one instruction where the CPU has it.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mpopcnt HULLMAP_HAS_POPCNT)
if(HULLMAP_HAS_POPCNT)
  set_source_files_properties(dense_stereo/semi_global_matching.cpp PROPERTIES COMPILE_OPTIONS -mpopcnt)
endif()
# The matcher also carries versions of its inner loops for AVX2 and AVX-512
# that the loader picks by the CPU it runs on (function multiversioning). A
# build for a named older target keeps only the versions that target has,
# so that it runs, and is tested, exactly the code such a CPU runs:
# x86-64-v3 the AVX2 one, x86-64 and x86-64-v2 the plain one.
if(HULLMAP_ARCH MATCHES "^x86-64(-v2)?$")
  set(HULLMAP_WIDEST_VECTOR_VERSION 1)
elseif(HULLMAP_ARCH STREQUAL "x86-64-v3")
  set(HULLMAP_WIDEST_VECTOR_VERSION 3)
else()
  set(HULLMAP_WIDEST_VECTOR_VERSION 4)
endif()
set_property(SOURCE dense_stereo/semi_global_matching.cpp APPEND PROPERTY
  COMPILE_DEFINITIONS HULLMAP_WIDEST_VECTOR_VERSION=${HULLMAP_WIDEST_VECTOR_VERSION})

# Depth-map fusion. PCL (found at the top) only in cloud_filters.cpp: its
# headers take long to compile, and no other file needs them.
add_library(hullmap_fusion
  fusion/fusion_frame.cpp
  fusion/multi_view_fusion.cpp
  fusion/voxel_merge.cpp
  fusion/cloud_filters.cpp
  fusion/dive_frames.cpp
  fusion/frame_cache.cpp
  fusion/dive_fusion.cpp
  fusion/depth_points.cpp)
target_include_directories(hullmap_fusion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hullmap_fusion
  PUBLIC hullmap_stereo hullmap_dataset opencv_core
  PRIVATE opencv_imgproc OpenMP::OpenMP_CXX ${PCL_LIBRARIES})
target_include_directories(hullmap_fusion SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(hullmap_fusion PRIVATE ${PCL_DEFINITIONS})

# Coverage: which views see each face of the mesh, how well, per region
# of the hull, and the gaps. The hull's form is the simulator's section
# (libs/simulator/hull_form.h).
add_library(hullmap_coverage
  coverage/face_coverage.cpp
  coverage/hull_description.cpp
  coverage/surface_frame.cpp
  coverage/coverage_map.cpp
  coverage/coverage_pictures.cpp
  coverage/dive_coverage.cpp
  coverage/true_coverage.cpp
  coverage/fouling_estimate.cpp
  coverage/image_footprints.cpp)
target_include_directories(hullmap_coverage PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hullmap_coverage
  PUBLIC hullmap_geometry hullmap_simulator opencv_core nlohmann_json::nlohmann_json
  PRIVATE opencv_imgproc OpenMP::OpenMP_CXX)
