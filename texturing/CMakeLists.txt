# The texturing stage: the view of each face (which faces each view sees is
# libs/geometry's), the texture atlas, and the model as glTF.
# Debian's tinygltf (found at the top) is a shared library; its header
# includes stb_image (from /usr/include/stb) and nlohmann's json. The
# implementation macros are not defined here: the library holds the code.
add_library(hullmap_texturing
  selection/potts_labelling.cpp
  selection/view_selection.cpp
  radiometry/lighting_model.cpp
  radiometry/lighting_fit.cpp
  atlas/chart_raster.cpp
  atlas/chart_packing.cpp
  atlas/texture_atlas.cpp
  levelling/page_charts.cpp
  levelling/seam_levelling.cpp
  levelling/local_seam_levelling.cpp
  gltf/glb_export.cpp
  gltf/glb_import.cpp
  atlas/welded_model.cpp
  atlas/page_sampling.cpp
  evaluation/model_rendering.cpp
  evaluation/image_similarity.cpp
  evaluation/colour_steps.cpp
  evaluation/texture_evaluation.cpp
  dive_texturing.cpp)
target_include_directories(hullmap_texturing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(hullmap_texturing SYSTEM PRIVATE /usr/include/stb)
target_link_libraries(hullmap_texturing
  PUBLIC hullmap_dataset hullmap_geometry hullmap_restoration opencv_core nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE TinyGLTF::TinyGLTF stb opencv_imgproc Boost::headers OpenMP::OpenMP_CXX)
