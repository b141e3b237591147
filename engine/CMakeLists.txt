# Backend-neutral core. Sources are globbed so that parallel work on separate files never
# edits the same list; each file holds one job (see the file's first comment).
file(GLOB RAIO_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(raio_engine STATIC ${RAIO_ENGINE_SOURCES})
target_include_directories(raio_engine PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
find_package(draco CONFIG REQUIRED)
target_link_libraries(raio_engine
  PUBLIC raio_kernel_headers glm::glm TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE TinyGLTF::TinyGLTF OpenImageIO::OpenImageIO draco::draco)

add_subdirectory(vulkan)

# engine/version.cpp: the version and build facts, and the git revision from a header
# regenerated on every build (tools/package/git_revision.cmake).
set(raio_build_info ${CMAKE_BINARY_DIR}/generated/raio_build_info.h)
add_custom_target(raio_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${raio_build_info}
          -P ${CMAKE_SOURCE_DIR}/tools/package/git_revision.cmake
  BYPRODUCTS ${raio_build_info}
  COMMENT "git revision")
add_dependencies(raio_engine raio_build_info)
set_source_files_properties(version.cpp PROPERTIES
  INCLUDE_DIRECTORIES ${CMAKE_BINARY_DIR}/generated
  COMPILE_DEFINITIONS "RAIO_VERSION_STRING=\"${PROJECT_VERSION}\";RAIO_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";RAIO_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";RAIO_SANITIZERS=\"${RAIO_SANITIZE}\"")
