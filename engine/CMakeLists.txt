# Backend-neutral core. Sources are globbed so that parallel work on separate files never
# edits the same list; each file holds one job (see the file's first comment).
file(GLOB RAIO_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(raio_engine STATIC ${RAIO_ENGINE_SOURCES})
target_include_directories(raio_engine PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
find_package(draco CONFIG REQUIRED)
target_link_libraries(raio_engine
  PUBLIC raio_kernel_headers glm::glm TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE TinyGLTF::TinyGLTF OpenImageIO::OpenImageIO draco::draco)

add_subdirectory(vulkan)
