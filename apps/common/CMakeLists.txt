# What every command-line tool shares: main() with the usage-error conventions, logging by
# level, "did you mean" suggestions, --version, shell completion, data files beside the
# executable.
file(GLOB RAIO_APP_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(raio_app_common STATIC ${RAIO_APP_COMMON_SOURCES})
target_include_directories(raio_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raio_app_common PUBLIC raio_engine raio_cpu CLI11::CLI11)
if(TARGET raio_vulkan)
  target_link_libraries(raio_app_common PUBLIC raio_vulkan)
  target_compile_definitions(raio_app_common PRIVATE RAIO_HAS_VULKAN=1)
endif()
# Data files are found relative to the executable (data_files.h): the build tree gets the same
# layout as an installed prefix, <bindir>/../share/raio.
file(RELATIVE_PATH raio_data_relative "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${CMAKE_INSTALL_DATADIR}/raio")
set(RAIO_DATA_RELATIVE ${raio_data_relative} PARENT_SCOPE)
target_compile_definitions(raio_app_common PRIVATE RAIO_DATA_RELATIVE="${raio_data_relative}")
