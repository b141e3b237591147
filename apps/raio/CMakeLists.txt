file(GLOB RAIO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(raio ${RAIO_APP_SOURCES})
target_link_libraries(raio PRIVATE raio_engine raio_cpu raio_scenes CLI11::CLI11 nlohmann_json::nlohmann_json)
if(TARGET raio_vulkan)
  target_link_libraries(raio PRIVATE raio_vulkan)
  target_compile_definitions(raio PRIVATE RAIO_HAS_VULKAN=1)
endif()
target_compile_definitions(raio PRIVATE RAIO_VERSION="${PROJECT_VERSION}")
# Data files are found relative to the executable (data_files.h): the build tree gets the same
# layout as an installed prefix, <bindir>/../share/raio.
file(RELATIVE_PATH raio_data_relative "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${CMAKE_INSTALL_DATADIR}/raio")
target_compile_definitions(raio PRIVATE RAIO_DATA_RELATIVE="${raio_data_relative}")
configure_file(${CMAKE_SOURCE_DIR}/tools/charts.py ${CMAKE_CURRENT_BINARY_DIR}/${raio_data_relative}/charts.py COPYONLY)
