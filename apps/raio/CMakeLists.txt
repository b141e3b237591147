add_subdirectory(profile)
file(GLOB RAIO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(raio ${RAIO_APP_SOURCES})
# Unity builds (CI): profile_accuracy.cpp and profile_stability.cpp each have a file-local method_name.
set_source_files_properties(profile_stability.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(raio PRIVATE raio_app_common raio_profile raio_engine raio_cpu raio_scenes CLI11::CLI11 nlohmann_json::nlohmann_json)
if(TARGET raio_vulkan)
  target_link_libraries(raio PRIVATE raio_vulkan)
  target_compile_definitions(raio PRIVATE RAIO_HAS_VULKAN=1)
endif()
target_compile_definitions(raio PRIVATE RAIO_VERSION="${PROJECT_VERSION}")
# The chart script where data_files.h looks for it: <bindir>/../share/raio, in the build tree too.
configure_file(${CMAKE_SOURCE_DIR}/tools/charts.py ${CMAKE_CURRENT_BINARY_DIR}/${RAIO_DATA_RELATIVE}/charts.py COPYONLY)
raio_app_docs(raio COMMANDS render info profile completion
              DESCRIPTION "a hybrid stream ray tracer (Vulkan compute and multithreaded CPU)")
