# One executable per tests/test_*.cpp, each test registered with CTest (gtest_discover_tests).
# tests/support/ holds generators shared by several tests (meshes, glTF writers).
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

file(GLOB RAIO_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(raio_test_support STATIC ${RAIO_TEST_SUPPORT})
target_include_directories(raio_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# OpenImageIO: tests write the texture and environment images they load.
# raio_profile: test_profile checks its statistics, test_vulkan_cross_backend uses its stability cases.
target_link_libraries(raio_test_support PUBLIC raio_engine raio_cpu raio_vulkan raio_scenes GTest::gtest nlohmann_json::nlohmann_json
  OpenImageIO::OpenImageIO raio_app_common raio_profile)
target_compile_definitions(raio_test_support PUBLIC
  RAIO_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  RAIO_BINARY_DIR="${CMAKE_BINARY_DIR}"
  RAIO_EXE="$<TARGET_FILE:raio>")

file(GLOB RAIO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# One precompiled header for every test program, compiled once: GoogleTest and the headers most
# of them read were the largest part of each test's compile, and the test programs the largest
# part of a from-scratch build (CI builds twice from scratch).
set(pch_owner "")
foreach(src ${RAIO_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE raio_test_support GTest::gtest_main)
  # One source: a unity build would gain nothing, and GCC warns (-Wsubobject-linkage) about test
  # fixtures in anonymous namespaces once the file is included from a generated one.
  set_target_properties(${name} PROPERTIES UNITY_BUILD OFF)
  if(pch_owner STREQUAL "")
    target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <algorithm> <cmath> <cstring> <filesystem>
                              <fstream> <random> <string> <vector> support/render_helpers.h)
    set(pch_owner ${name})
  else()
    target_precompile_headers(${name} REUSE_FROM ${pch_owner})
  endif()
  add_dependencies(${name} raio)
  if(TARGET raio-view)
    add_dependencies(${name} raio-view)  # test_view runs the preview binary
  endif()
  set(props LABELS ${name})
  if(name STREQUAL "test_view")
    # Each case starts its own `xvfb-run -a`, which races for a display number when two start
    # at once under ctest -j: run them one at a time.
    list(APPEND props RESOURCE_LOCK xvfb)
  endif()
  if(RAIO_SANITIZE)
    # One process per test program: a sanitized process needs ~0.5 s to start (the dynamic
    # linker resolves every Debian library's symbols against the sanitizer's interceptors),
    # which, paid per test case, was a third of the sanitizer job. The programs that run for
    # minutes under the sanitizers are split into gtest shards, started first (COST), so that
    # two cores do not wait on one of them at the end.
    set(shards 1)
    if(name MATCHES "^test_(bvh|vulkan_cross_backend|hybrid)$")
      set(shards 3)
    elseif(name MATCHES "^test_(cli|cli_devices|profile|sample_assets|watertight|cli_conventions)$")
      set(shards 2)
    endif()
    if(shards EQUAL 1)
      add_test(NAME ${name} COMMAND ${name})
      set_tests_properties(${name} PROPERTIES ${props})
    else()
      math(EXPR last "${shards} - 1")
      foreach(k RANGE ${last})
        add_test(NAME ${name}.shard${k} COMMAND ${name})
        set_tests_properties(${name}.shard${k} PROPERTIES ${props} COST 100
                             ENVIRONMENT "GTEST_TOTAL_SHARDS=${shards};GTEST_SHARD_INDEX=${k}")
      endforeach()
    endif()
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
  endif()
endforeach()

add_subdirectory(fuzz)

# The package as someone else's project sees it (tests/consumer/run.sh). Not in sanitizer or
# fuzzing builds: their static libraries need the instrumented runtime in every consumer.
if(NOT RAIO_SANITIZE AND NOT RAIO_FUZZ)
  add_test(NAME consumer_project
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/consumer-work)
  set_tests_properties(consumer_project PROPERTIES LABELS consumer TIMEOUT 300)
endif()

if(RAIO_SANITIZE MATCHES "address|leak")
  # Built without sanitizers: it is preloaded into uninstrumented processes too (xvfb-run, python).
  add_library(raio_keep_loaded SHARED sanitizer/keep_loaded.cpp)
  target_compile_options(raio_keep_loaded PRIVATE -fno-sanitize=all)
  target_link_options(raio_keep_loaded PRIVATE -fno-sanitize=all)
endif()

add_subdirectory(farm)

# tools/charts.py on raio profile's JSON (pytest, Debian's Python with matplotlib).
if(NOT RAIO_SANITIZE AND RAIO_FARM_PYTHON_RESOLVED)
  add_test(NAME charts.test_charts
           COMMAND ${RAIO_FARM_PYTHON_RESOLVED} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/charts/test_charts.py)
  set_tests_properties(charts.test_charts PROPERTIES LABELS charts TIMEOUT 300
                       ENVIRONMENT "RAIO_EXE=$<TARGET_FILE:raio>;RAIO_SOURCE_DIR=${CMAKE_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
add_subdirectory(python)
