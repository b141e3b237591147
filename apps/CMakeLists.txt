add_subdirectory(raio)
if(RAIO_BUILD_VIEWER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/raio-view/CMakeLists.txt)
  add_subdirectory(raio-view)
endif()
