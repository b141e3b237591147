file(GLOB RAIO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(raio ${RAIO_APP_SOURCES})
target_link_libraries(raio PRIVATE raio_engine raio_cpu raio_scenes CLI11::CLI11 nlohmann_json::nlohmann_json)
if(TARGET raio_vulkan)
  target_link_libraries(raio PRIVATE raio_vulkan)
  target_compile_definitions(raio PRIVATE RAIO_HAS_VULKAN=1)
endif()
target_compile_definitions(raio PRIVATE RAIO_VERSION="${PROJECT_VERSION}")
# raio_git_revision.h: the commit in `raio --version`, refreshed on every build.
add_custom_target(raio_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/raio_git_revision.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_revision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/raio_git_revision.h
  COMMENT "raio --version: git revision")
add_dependencies(raio raio_git_revision)
target_include_directories(raio PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
