# raio-view: the windowed preview. The only target that links GLFW; it needs the Vulkan
# library for presenting even when it renders on the CPU backend.
find_package(glfw3 CONFIG)
if(NOT glfw3_FOUND OR NOT TARGET raio_vulkan)
  message(STATUS "raio-view: skipped (needs GLFW 3 and the Vulkan backend)")
  return()
endif()

file(GLOB RAIO_VIEW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(raio-view ${RAIO_VIEW_SOURCES})
# Unity builds (CI): presenter.cpp must see GLFW_INCLUDE_VULKAN before GLFW's header is first read.
set_source_files_properties(presenter.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(raio-view PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raio-view PRIVATE raio_app_common raio_engine raio_cpu raio_vulkan raio_scenes glfw CLI11::CLI11)
target_compile_definitions(raio-view PRIVATE RAIO_HAS_VULKAN=1 RAIO_VERSION="${PROJECT_VERSION}")
raio_app_docs(raio-view NO_COMMANDS DESCRIPTION "interactive progressive preview of a scene (CPU or Vulkan backend)")
