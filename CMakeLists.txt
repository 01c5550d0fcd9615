cmake_minimum_required(VERSION 3.25)
project(glanz VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The executable lands at build/glanz, where the README and the tests expect it.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # Paths under the source tree are hashed relative to it, so that a fresh
  # checkout elsewhere (as CI makes) reuses the cache.
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} ${CCACHE_PROGRAM})
endif()

option(GLANZ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GLANZ_TESTS "Build the test suite" ON)
option(GLANZ_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang++)" OFF)

find_package(embree 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian 12's OpenImageIO config names /usr/include/opencv4 as an include
# directory even when OpenCV is not installed; CMake refuses missing paths,
# and glanz uses no OpenCV, so drop the directories that do not exist.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
set(_oiio_existing "")
foreach(_dir IN LISTS _oiio_inc)
  if(EXISTS "${_dir}")
    list(APPEND _oiio_existing "${_dir}")
  endif()
endforeach()
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_existing}")
find_package(OpenEXR REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(assimp REQUIRED)

add_compile_options(-Wall -Wextra)
# Value-safe floating-point options that let loops over packet lanes become
# SIMD code: no errno from sqrt (nothing reads it), and no assumption that a
# float operation may trap (glanz never unmasks FP exceptions), which is what
# stops the compiler from turning lane-wise branches into selects. Neither
# changes a result; reassociation and FMA contraction stay off.
add_compile_options(-fno-math-errno -fno-trapping-math -ffp-contract=off)

# The lane loops of the shading code (16 lanes per packet) run as wide as the
# CPU allows: glanz is built from source on the machine that runs it, so by
# default it compiles for that CPU. The CPU is named explicitly (not
# -march=native) so that a compiler cache never hands one CPU's objects to
# another. Results do not depend on the vector width: FMA contraction is off
# and no loop reassociates.
option(GLANZ_NATIVE "Compile for the CPU of the building machine" ON)
set(GLANZ_MARCH "x86-64")
if(GLANZ_NATIVE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -march=native -Q --help=target
                  OUTPUT_VARIABLE _gcc_target ERROR_QUIET RESULT_VARIABLE _gcc_rc)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -march=native -### -x c++ -c /dev/null
                  ERROR_VARIABLE _clang_target OUTPUT_QUIET RESULT_VARIABLE _clang_rc)
  if(_gcc_rc EQUAL 0 AND _gcc_target MATCHES "-march=[ \t]+([a-z0-9_-]+)")
    set(GLANZ_MARCH "${CMAKE_MATCH_1}")
  elseif(_clang_target MATCHES "\"-target-cpu\" \"([a-z0-9_-]+)\"")
    set(GLANZ_MARCH "${CMAKE_MATCH_1}")
  endif()
  if(NOT GLANZ_MARCH STREQUAL "x86-64")
    add_compile_options(-march=${GLANZ_MARCH})
  endif()
  # A compiler may not know the CPU by name and pick an older one without
  # AVX-512 (GCC 12 names Zen 4 znver3): the AVX-512 subsets the CPU has are
  # then named too. With AVX-512 the 16 lanes of a packet fill one 512-bit
  # register, so the loops over them prefer that width.
  if(_gcc_rc EQUAL 0)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -march=${GLANZ_MARCH} -Q --help=target
                    OUTPUT_VARIABLE _gcc_named ERROR_QUIET)
    foreach(_isa avx512f avx512cd avx512vl avx512bw avx512dq)
      if(_gcc_target MATCHES "-m${_isa}[ \t]+\\[enabled\\]")
        set(GLANZ_AVX512 ON)
        if(NOT _gcc_named MATCHES "-m${_isa}[ \t]+\\[enabled\\]")
          add_compile_options(-m${_isa})
          string(APPEND GLANZ_MARCH "+${_isa}")
        endif()
      endif()
    endforeach()
    if(GLANZ_AVX512)
      add_compile_options(-mprefer-vector-width=512)
    endif()
  endif()
endif()
message(STATUS "glanz: compiling for CPU ${GLANZ_MARCH}")
# core/atan2_lanes.h takes glibc's vector atan2 (libmvec) where the code is
# compiled with AVX2: linked as needed, so that other builds do not load it.
set(GLANZ_MVEC -Wl,--push-state,--as-needed mvec -Wl,--pop-state)
add_compile_definitions(GLANZ_MARCH="${GLANZ_MARCH}")
if(GLANZ_SANITIZE)
  # GCC's "undefined" leaves out float-to-integer conversions out of range,
  # which clang's includes: named here.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

add_subdirectory(renderer)
add_subdirectory(tools)
option(GLANZ_PYTHON_MODULE "Build the Python module (needs pybind11 and NumPy)" ON)
if(GLANZ_PYTHON_MODULE)
  add_subdirectory(python)
endif()
if(GLANZ_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GLANZ_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
