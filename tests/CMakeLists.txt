# One test binary: every tests/*_test.cpp, linked to the library.
file(GLOB GLANZ_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(glanz_tests ${GLANZ_TEST_SOURCES})
target_link_libraries(glanz_tests PRIVATE glanz_core OpenImageIO::OpenImageIO GTest::gtest_main)
# Tests that run the command line need the executable and the shipped files.
target_compile_definitions(glanz_tests PRIVATE
  GLANZ_EXE="$<TARGET_FILE:glanz>"
  GLANZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(glanz_tests glanz)
# A stand-in for glanz-import that crashes, hangs or lies on request.
add_executable(fake_importer fake_importer.cpp)
target_link_libraries(fake_importer PRIVATE glanz_core)
target_link_options(fake_importer PRIVATE -Wl,--as-needed)
target_compile_definitions(glanz_tests PRIVATE FAKE_IMPORTER_EXE="$<TARGET_FILE:fake_importer>")
add_dependencies(glanz_tests fake_importer)
include(GoogleTest)
gtest_discover_tests(glanz_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)

# gl_reference: OpenGL's own flat / Gouraud / Phong images through Mesa's
# OSMesa, for the comparison test. Built only when OSMesa and the GL headers
# are there; the test skips itself otherwise (and fails under CI=true).
# libOSMesa must come before any libGL (see gl_reference/README.md).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
endif()
find_path(GLANZ_GLEXT_INCLUDE GL/glext.h)
if(OSMESA_FOUND AND GLANZ_GLEXT_INCLUDE)
  add_executable(gl_reference gl_reference/gl_reference.cpp)
  target_include_directories(gl_reference PRIVATE ${PROJECT_SOURCE_DIR}/renderer)
  target_link_libraries(gl_reference PRIVATE PkgConfig::OSMESA OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
  add_dependencies(glanz_tests gl_reference)
  target_compile_definitions(glanz_tests PRIVATE GL_REFERENCE_EXE="$<TARGET_FILE:gl_reference>")
else()
  message(STATUS "OSMesa not found: gl_reference is not built and its comparison test skips")
  target_compile_definitions(glanz_tests PRIVATE GL_REFERENCE_EXE="")
endif()

# The Python module's tests, one ctest entry per file, with the interpreter
# the module was built for.
if(TARGET glanz_python)
  file(GLOB GLANZ_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test IN LISTS GLANZ_PYTHON_TESTS)
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python.${name} COMMAND ${GLANZ_PYTHON} -m pytest -q -p no:cacheprovider ${test}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 900 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GLANZ_EXE=$<TARGET_FILE:glanz>")
  endforeach()
endif()
