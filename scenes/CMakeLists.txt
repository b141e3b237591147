# Built-in scenes: each scenes/*.gltf is embedded in the binary as text, so `raio render`
# with no scene (and `paper:f9`) needs no file next to the executable.
file(GLOB RAIO_EMBEDDED_SCENES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/paper_*.gltf)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenes_data.cpp)
add_custom_command(
  OUTPUT ${gen}
  COMMAND ${CMAKE_COMMAND} -DOUT=${gen} "-DFILES=${RAIO_EMBEDDED_SCENES}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_scenes.cmake
  DEPENDS ${RAIO_EMBEDDED_SCENES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_scenes.cmake
  VERBATIM)
file(GLOB RAIO_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(raio_scenes STATIC ${gen} ${RAIO_SCENE_SOURCES})
target_include_directories(raio_scenes PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(raio_scenes PUBLIC raio_engine)
