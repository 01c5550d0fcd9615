# Fuzz targets (libFuzzer), built with -DGLANZ_FUZZ=ON and clang:
#   CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DGLANZ_FUZZ=ON -DGLANZ_TESTS=OFF
#   ninja -C build-fuzz fuzz_scene fuzz_mesh fuzz_ply fuzz_obj && tools/ci_fuzz.sh
# The library is compiled a second time here, instrumented for coverage
# (-fsanitize=fuzzer-no-link) and with ASan and UBSan, so that the fuzzer
# sees inside the loader and the importer; glanz_core itself stays as it is.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GLANZ_FUZZ needs clang++ (libFuzzer): configure with CXX=clang++")
endif()

set(GLANZ_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

get_target_property(_core_sources glanz_core SOURCES)
get_target_property(_core_dir glanz_core SOURCE_DIR)
list(TRANSFORM _core_sources PREPEND "${_core_dir}/")
# The image code too (linked in, as in the tests: core/image_plugin.h).
get_target_property(_oiio_sources glanz_oiio_objects SOURCES)
list(TRANSFORM _oiio_sources PREPEND "${_core_dir}/")
list(APPEND _core_sources ${_oiio_sources})
# And the importers (Assimp, libdraco), which the fuzzers run in process.
get_target_property(_importer_sources glanz_importers SOURCES)
list(TRANSFORM _importer_sources PREPEND "${_core_dir}/")
list(APPEND _core_sources ${_importer_sources})
add_library(glanz_core_fuzz STATIC ${_core_sources})
target_include_directories(glanz_core_fuzz PUBLIC ${_core_dir})
target_compile_options(glanz_core_fuzz PRIVATE -fsanitize=fuzzer-no-link ${GLANZ_FUZZ_FLAGS})
target_link_libraries(glanz_core_fuzz
  PUBLIC glm::glm nlohmann_json::nlohmann_json TBB::tbb
  PRIVATE embree OpenImageIO::OpenImageIO assimp::assimp PkgConfig::LIBDEFLATE ${CMAKE_DL_LIBS} glanz_draco)

foreach(_target fuzz_scene fuzz_mesh fuzz_ply fuzz_obj)
  add_executable(${_target} ${_target}.cpp)
  target_link_libraries(${_target} PRIVATE glanz_core_fuzz embree OpenImageIO::OpenImageIO assimp::assimp glanz_draco)
  target_compile_options(${_target} PRIVATE -fsanitize=fuzzer ${GLANZ_FUZZ_FLAGS})
  # From the static library: image_plugin() looks for it by a weak reference,
  # which alone would not pull it in.
  target_link_options(${_target} PRIVATE -Wl,--undefined=glanz_image_plugin -fsanitize=fuzzer ${GLANZ_FUZZ_FLAGS})
  target_compile_definitions(${_target} PRIVATE GLANZ_SCENES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../scenes")
endforeach()
