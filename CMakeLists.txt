cmake_minimum_required(VERSION 3.25)
project(raio VERSION 0.1.0 DESCRIPTION "Hybrid stream ray tracer: Vulkan compute and CPU" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RAIO_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(RAIO_BUILD_TESTS "Build the test suite" ON)
option(RAIO_BUILD_VIEWER "Build raio-view (needs GLFW)" ON)
option(RAIO_BUILD_BENCH "Build the Embree comparison benchmark" ON)
set(RAIO_SANITIZE "" CACHE STRING
    "Build with sanitizers: address, undefined, leak, thread, comma-separated (empty: none)")
option(RAIO_FUZZ "Build the libFuzzer target tests/fuzz/fuzz_gltf (clang only)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries also go into the Python module (a shared object) and other people's programs.
# Nothing here is interposed at run time (the libraries are static), so -fPIC keeps -fPIE's
# inlining of a file's own functions.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
include(GNUInstallDirs)

# Portable x86-64 by default; both backends must round alike, so no contraction, no fast-math.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-fast-math)
# GCC 12 reports a false -Wrestrict inside libstdc++ for `"literal" + std::string` (GCC bug
# 105329); it would fail -Werror builds on code that is correct.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(RAIO_WERROR)
  add_compile_options(-Werror)
endif()

# -DRAIO_SANITIZE=address,undefined (or thread) instruments everything built here; the
# dependencies from Debian stay uninstrumented (see tools/dev.sh sanitize and tools/tsan.sh).
if(RAIO_SANITIZE)
  string(REPLACE "," ";" raio_sanitizers "${RAIO_SANITIZE}")
  foreach(san IN LISTS raio_sanitizers)
    if(NOT san MATCHES "^(address|undefined|leak|thread)$")
      message(FATAL_ERROR "RAIO_SANITIZE: unknown sanitizer '${san}' (address, undefined, leak, thread)")
    endif()
  endforeach()
  if("thread" IN_LIST raio_sanitizers AND ("address" IN_LIST raio_sanitizers OR "leak" IN_LIST raio_sanitizers))
    message(FATAL_ERROR "RAIO_SANITIZE: thread cannot be combined with address or leak")
  endif()
  # Line tables are enough for symbolized reports and keep the build fast.
  add_compile_options(-fsanitize=${RAIO_SANITIZE} -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${RAIO_SANITIZE})
  if("undefined" IN_LIST raio_sanitizers)
    # Undefined behaviour must fail the test that meets it, not scroll past in its log.
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()
if(RAIO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RAIO_FUZZ needs clang (libFuzzer): CXX=clang++-14")
  endif()
  # Coverage feedback from every library the fuzz target reaches; only it links the driver.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
find_package(glm CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
# Debian's OpenImageIO config names /usr/include/opencv4, which its package does not ship;
# CMake refuses a missing interface include directory, so drop it (see shared TOOLCHAIN.md).
foreach(prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(dirs OpenImageIO::OpenImageIO ${prop})
  if(dirs)
    list(FILTER dirs EXCLUDE REGEX "opencv4")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${prop} "${dirs}")
  endif()
endforeach()

add_subdirectory(kernels)
add_subdirectory(engine)
add_subdirectory(cpu)
add_subdirectory(scenes)
add_subdirectory(apps)
if(RAIO_BUILD_BENCH)
  add_subdirectory(tools)
endif()
include(tools/package/package.cmake)
if(RAIO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
