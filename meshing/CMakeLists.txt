# The meshing stage: surface reconstruction (CGAL), cleanup and decimation
# (OpenMesh). Each library only in the file that needs it: CGAL's headers
# alone take most of a minute to compile.
find_package(CGAL 5.5 REQUIRED)
# CGAL ships a FindOpenMesh module that would shadow OpenMesh's own config.
find_package(OpenMesh CONFIG REQUIRED)
add_library(hullmap_meshing
  reconstruction/point_thinning.cpp
  reconstruction/point_smoothing.cpp
  reconstruction/advancing_front.cpp
  reconstruction/scale_space.cpp
  reconstruction/surface_reconstruction.cpp
  tiling/cloud_tiles.cpp
  tiling/tiled_reconstruction.cpp
  cleanup/mesh_cleanup.cpp
  hull_meshing.cpp
  evaluation/surface_sampling.cpp
  evaluation/surface_distance.cpp
  evaluation/seen_surface.cpp
  evaluation/mesh_evaluation.cpp)
target_include_directories(hullmap_meshing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hullmap_meshing
  PUBLIC hullmap_dataset hullmap_camera Eigen3::Eigen
  PRIVATE OpenMP::OpenMP_CXX CGAL::CGAL OpenMeshCore OpenMeshTools)
# OpenMesh's headers use M_PI without asking for it.
target_compile_definitions(hullmap_meshing PRIVATE _USE_MATH_DEFINES)
# The jet fit's Eigen solvers (the 3 x 3 eigen solver, LDLT) are templates
# that Debian's static Ceres, built for plain x86-64, may instantiate too;
# the linker keeps one copy of each. A copy built for AVX-512 assumes
# 64-byte aligned blocks where its SSE2 callers give 16 (CGAL's jet fitting,
# once here, corrupted the heap of Ceres' covariance that way: calibrate air
# aborted with "double free or corruption"). This file is built for the
# target Ceres was, so whichever copy is kept, they agree.
set_property(SOURCE reconstruction/point_smoothing.cpp APPEND PROPERTY COMPILE_OPTIONS -march=x86-64 -mtune=generic)
