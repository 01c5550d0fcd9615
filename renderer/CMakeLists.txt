add_library(glanz_core STATIC
  accel/accel.cpp
  core/atomic_file.cpp
  core/cie_data.cpp
  core/reused_blocks.cpp
  core/color_space.cpp
  core/image_plugin.cpp
  core/rgb_to_spectrum.cpp
  core/sequence.cpp
  core/srgb.cpp
  core/spectrum.cpp
  lighting/area_estimators.cpp
  lighting/emitter_shapes.cpp
  lighting/visibility.cpp
  scene/area_light.cpp
  lighting/direct_lighting.cpp
  scene/ies.cpp
  render/ies_plot.cpp
  lighting/light_sample.cpp
  lighting/polygon_integral.cpp
  lighting/quad_cosine_lanes.cpp
  lighting/quad_sample_lanes.cpp
  lighting/spectral_colors.cpp
  lighting/spherical_sampling.cpp
  scene/camera.cpp
  scene/conventions.cpp
  render/compare.cpp
  render/error.cpp
  render/exr_plugin.cpp
  render/image_output.cpp
  render/merge.cpp
  render/plan.cpp
  render/plan_info.cpp
  render/png_file.cpp
  render/progress.cpp
  render/render.cpp
  render/run.cpp
  render/spectral.cpp
  scene/gltf_check.cpp
  scene/gltf_import.cpp
  scene/isolated_import.cpp
  scene/json_fields.cpp
  scene/json_text.cpp
  scene/load_scene.cpp
  scene/mesh_import.cpp
  scene/mesh_weld.cpp
  scene/normals.cpp
  scene/obj_reader.cpp
  scene/overrides.cpp
  scene/ply_reader.cpp
  scene/prepare.cpp
  scene/shapes.cpp
  scene/spectral_scene.cpp
  scene/textures.cpp
  scene/transform.cpp
  scene/value_origin.cpp
  scene/vertex_shadow_starts.cpp
  shading/flat.cpp
  shading/gouraud.cpp
  shading/packet_triangles.cpp
  shading/phong.cpp
  shading/shade.cpp
  shading/surface.cpp
  shading/texture.cpp
  shading/vertex_cache.cpp
  shading/vertex_lighting.cpp
)
target_include_directories(glanz_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(glanz_core
  PUBLIC glm::glm nlohmann_json::nlohmann_json TBB::tbb
  PRIVATE embree PkgConfig::LIBDEFLATE ${GLANZ_MVEC} ${CMAKE_DL_LIBS})

# The code on OpenImageIO (core/image_plugin.h). Linked into the programs
# that start rarely (tests, tools, the Python module); for glanz it is the
# plugin glanz_oiio.so beside the executable, loaded on first use, since
# loading libOpenImageIO's ~260 libraries costs any process 0.5 s.
add_library(glanz_oiio_objects OBJECT
  oiio/compare.cpp
  oiio/ies_plot.cpp
  oiio/image_file.cpp
  oiio/plugin.cpp
  oiio/textures.cpp
)
set_target_properties(glanz_oiio_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(glanz_oiio_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(glanz_oiio_objects PUBLIC OpenImageIO::OpenImageIO glm::glm nlohmann_json::nlohmann_json)

# The plugin holds only renderer/oiio/ (no glanz_core: --no-undefined
# proves it needs none, so no state of glanz's exists twice) and exports
# only glanz_image_plugin (exports.map): the executable and the plugin
# cannot interpose on each other's symbols.
add_library(glanz_oiio MODULE)
target_link_libraries(glanz_oiio PRIVATE glanz_oiio_objects)
set_target_properties(glanz_oiio PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/oiio/exports.map)
target_link_options(glanz_oiio PRIVATE -Wl,--no-undefined -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/oiio/exports.map)

# The EXR encoder on OpenEXR (render/exr_file.h), a plugin of its own:
# linked into glanz, OpenEXR's libraries would cost every start-up. Like
# glanz_oiio.so it needs no glanz_core (--no-undefined) and exports one
# symbol. Programs of the build that are not beside it (tests, tools, the
# Python module) load it from where it was built.
add_library(glanz_exr MODULE render/exr_file.cpp)
target_include_directories(glanz_exr PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(glanz_exr PRIVATE OpenEXR::OpenEXR OpenEXR::OpenEXRCore PkgConfig::LIBDEFLATE TBB::tbb)
set_target_properties(glanz_exr PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/exr_exports.map)
target_link_options(glanz_exr PRIVATE -Wl,--no-undefined -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/render/exr_exports.map)
add_dependencies(glanz_core glanz_exr)
set_source_files_properties(render/exr_plugin.cpp PROPERTIES
  COMPILE_DEFINITIONS "GLANZ_EXR_PLUGIN=\"$<TARGET_FILE:glanz_exr>\"")

# libdraco (Debian's libdraco-dev) decodes KHR_draco_mesh_compression
# (scene/gltf_draco.h), found by its header and library.
find_path(DRACO_INCLUDE_DIR draco/compression/decode.h)
find_library(DRACO_LIBRARY draco)
if(NOT DRACO_INCLUDE_DIR OR NOT DRACO_LIBRARY)
  message(FATAL_ERROR "libdraco not found: install libdraco-dev (tools/setup.sh)")
endif()
add_library(glanz_draco INTERFACE)
target_include_directories(glanz_draco SYSTEM INTERFACE ${DRACO_INCLUDE_DIR})
target_link_libraries(glanz_draco INTERFACE ${DRACO_LIBRARY})

# The third-party importers, Assimp and libdraco, which glanz_core reaches by
# weak references (scene/mesh_import.h, scene/gltf_draco.h). Objects, so that
# a program linked with them has them though nothing names them strongly:
# the helper, the tests, the tools and the Python module. The glanz
# executable goes without, and imports such files only in the helper:
# loading Assimp and libdraco would cost each of its start-ups about 6 ms.
add_library(glanz_importers OBJECT scene/assimp_import.cpp scene/gltf_draco.cpp)
target_link_libraries(glanz_importers PUBLIC glanz_core assimp::assimp glanz_draco)

# The helper that imports one mesh file in a process of its own
# (scene/isolated_import.h). --as-needed: it links only what the import uses
# (Assimp), not the image libraries, so that it starts in milliseconds.
add_executable(glanz-import cli/import_main.cpp)
target_link_libraries(glanz-import PRIVATE glanz_core glanz_importers)
target_link_options(glanz-import PRIVATE -Wl,--as-needed)
# Where glanz_core looks for it when it is not beside the running program.
set_source_files_properties(scene/isolated_import.cpp PROPERTIES
  COMPILE_DEFINITIONS "GLANZ_IMPORT_HELPER=\"$<TARGET_FILE:glanz-import>\"")

add_executable(glanz cli/main.cpp)
target_link_libraries(glanz PRIVATE glanz_core)
add_dependencies(glanz glanz-import glanz_oiio glanz_exr)
