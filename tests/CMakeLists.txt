# One test binary: every tests/*_test.cpp, linked to the library.
file(GLOB GLANZ_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(glanz_tests ${GLANZ_TEST_SOURCES})
target_link_libraries(glanz_tests PRIVATE glanz_core glanz_importers glanz_oiio_objects GTest::gtest_main glanz_draco)
# Tests that run the command line need the executable and the shipped files.
target_compile_definitions(glanz_tests PRIVATE
  GLANZ_EXE="$<TARGET_FILE:glanz>"
  GLANZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(glanz_tests glanz)
# The tools' --help is tested too.
target_compile_definitions(glanz_tests PRIVATE BENCH_EXE="$<TARGET_FILE:bench>" TCS_CHART_EXE="$<TARGET_FILE:tcs_chart>")
add_dependencies(glanz_tests bench tcs_chart)
# A stand-in for glanz-import that crashes, hangs or lies on request.
add_executable(fake_importer fake_importer.cpp)
target_link_libraries(fake_importer PRIVATE glanz_core glanz_importers)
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

# The render farm (tools/slurm) on a single-node Slurm cluster on this
# machine. The fixture starts it, or reuses the one CI started, and stops
# only what it started; the tests skip only where Slurm cannot start.
set(FARM_MARKER ${CMAKE_BINARY_DIR}/farm-cluster.marker)
add_test(NAME farm_cluster_start COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/cluster_fixture.sh start ${FARM_MARKER})
add_test(NAME farm_cluster_stop COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/cluster_fixture.sh stop ${FARM_MARKER})
set_tests_properties(farm_cluster_start PROPERTIES FIXTURES_SETUP slurm SKIP_RETURN_CODE 77)
set_tests_properties(farm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm)
foreach(farm_test tiles sweep kill)
  add_test(NAME farm_${farm_test}
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/slurm/farm_test.py ${farm_test}
                   --glanz $<TARGET_FILE:glanz> --work ${CMAKE_BINARY_DIR}/farm-tests --marker ${FARM_MARKER})
  set_tests_properties(farm_${farm_test} PROPERTIES FIXTURES_REQUIRED slurm SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()
foreach(farm_test usage incomplete)
  add_test(NAME farm_${farm_test}
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/slurm/farm_test.py ${farm_test}
                   --glanz $<TARGET_FILE:glanz> --work ${CMAKE_BINARY_DIR}/farm-tests)
endforeach()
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
