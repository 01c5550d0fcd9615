# The Python module `glanz` (docs/python.md), built to build/python/glanz*.so.
# It needs an interpreter with NumPy: Debian's /usr/bin/python3 unless
# -DPython3_EXECUTABLE=... names another (a pyenv python3 first on PATH often
# has no NumPy, and FindPython would take it).
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the glanz module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND OR NOT pybind11_FOUND)
  message(STATUS "glanz: no Python module (needs pybind11-dev, python3-dev and python3-numpy for ${Python3_EXECUTABLE})")
  set(GLANZ_PYTHON "" CACHE INTERNAL "")
  return()
endif()
set(GLANZ_PYTHON "${Python3_EXECUTABLE}" CACHE INTERNAL "The interpreter of the module and its tests")

# A shared module needs position-independent code; the CLI's render_tile runs
# as many instructions either way (docs/python.md), so there is one library.
set_target_properties(glanz_core glanz_importers PROPERTIES POSITION_INDEPENDENT_CODE ON)

pybind11_add_module(glanz_python MODULE NO_EXTRAS glanz_module.cpp)
target_link_libraries(glanz_python PRIVATE glanz_core glanz_importers glanz_oiio_objects)
set_target_properties(glanz_python PROPERTIES OUTPUT_NAME glanz LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
add_dependencies(glanz_python glanz-import)

# cmake --install: into the interpreter's site-packages, or
# -DGLANZ_PYTHON_INSTALL_DIR=DIR (relative: under --prefix).
set(GLANZ_PYTHON_INSTALL_DIR "${Python3_SITEARCH}" CACHE PATH "Where cmake --install puts the glanz module")
install(TARGETS glanz_python LIBRARY DESTINATION "${GLANZ_PYTHON_INSTALL_DIR}" COMPONENT python)
