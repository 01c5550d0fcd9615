add_library(glanz_core STATIC
  accel/accel.cpp
  core/cie_data.cpp
  core/color_space.cpp
  core/rgb_to_spectrum.cpp
  core/sequence.cpp
  core/spectrum.cpp
  lighting/area_estimators.cpp
  lighting/area_light.cpp
  lighting/direct_lighting.cpp
  lighting/ies.cpp
  lighting/ies_plot.cpp
  lighting/light_sample.cpp
  lighting/polygon_integral.cpp
  lighting/spherical_sampling.cpp
  render/camera.cpp
  render/image_output.cpp
  render/plan.cpp
  render/progress.cpp
  render/render.cpp
  render/run.cpp
  render/spectral.cpp
  scene/gltf_check.cpp
  scene/isolated_import.cpp
  scene/json_fields.cpp
  scene/load_scene.cpp
  scene/mesh_import.cpp
  scene/normals.cpp
  scene/overrides.cpp
  scene/shapes.cpp
  scene/spectral_scene.cpp
  scene/transform.cpp
  shading/surface.cpp
  shading/vertex_lighting.cpp
)
target_include_directories(glanz_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(glanz_core
  PUBLIC glm::glm nlohmann_json::nlohmann_json TBB::tbb
  PRIVATE embree OpenImageIO::OpenImageIO assimp::assimp)

add_executable(glanz cli/main.cpp)
target_link_libraries(glanz PRIVATE glanz_core)
