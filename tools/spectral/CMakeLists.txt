# tcs_chart: the CIE test colour samples in RGB and spectral mode, ΔE2000
# between the two, and the spectral/RGB time ratio (docs/spectral/).
add_executable(tcs_chart ${CMAKE_CURRENT_LIST_DIR}/tcs_chart.cpp)
target_link_libraries(tcs_chart PRIVATE glanz_core glanz_importers glanz_oiio_objects)
target_compile_definitions(tcs_chart PRIVATE GLANZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
