# bench: glanz's render against raw Embree calls on the same rays. It calls
# Embree directly (a tool, outside renderer/), so it links embree itself.
add_executable(bench bench.cpp)
target_link_libraries(bench PRIVATE glanz_core glanz_importers glanz_oiio_objects embree TBB::tbb)
target_compile_definitions(bench PRIVATE GLANZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_subdirectory(spectral)

# holes: how many rays slip through a closed mesh, robust against fast mode.
add_executable(holes holes.cpp)
target_link_libraries(holes PRIVATE glanz_core glanz_importers glanz_oiio_objects embree TBB::tbb)
