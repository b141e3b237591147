# `cmake --install BUILD --prefix P`: the apps, the libraries with their public headers, a CMake
# package (find_package(Raio CONFIG) -> Raio::engine, Raio::cpu, Raio::vulkan, Raio::scenes,
# Raio::kernels, Raio::kernel_headers; RaioConfigVersion.cmake), a pkg-config file (raio.pc)
# and the data files raio finds beside its executable (share/raio).
include(CMakePackageConfigHelpers)

set(raio_libraries raio_kernel_headers raio_kernels raio_engine raio_cpu raio_scenes)
if(TARGET raio_vulkan)
  list(APPEND raio_libraries raio_vulkan)
endif()
# Headers are installed under include/raio in the source tree's layout, so the installed
# headers' includes ("engine/scene.h", "shared/layout.h", "scene_source.h") resolve as in-tree.
set(raio_include ${CMAKE_INSTALL_INCLUDEDIR}/raio)
foreach(lib IN LISTS raio_libraries)
  string(REGEX REPLACE "^raio_" "" short ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${short})
  add_library(Raio::${short} ALIAS ${lib})
endforeach()
target_include_directories(raio_kernel_headers INTERFACE $<INSTALL_INTERFACE:${raio_include}/kernels>)
# The shared formulas round alike on both backends only without contraction (top CMakeLists).
target_compile_options(raio_kernel_headers INTERFACE $<INSTALL_INTERFACE:-ffp-contract=off>)
target_include_directories(raio_engine PUBLIC $<INSTALL_INTERFACE:${raio_include}>
                                              $<INSTALL_INTERFACE:${raio_include}/engine>)
target_include_directories(raio_scenes PUBLIC $<INSTALL_INTERFACE:${raio_include}/scenes>)
target_compile_features(raio_engine PUBLIC cxx_std_20)

install(TARGETS ${raio_libraries} EXPORT RaioTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${raio_include})
foreach(dir engine cpu scenes kernels)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/${dir}/ DESTINATION ${raio_include}/${dir}
          FILES_MATCHING PATTERN "*.h" PATTERN "*_internal.h" EXCLUDE)
endforeach()
install(TARGETS raio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET raio-view)
  install(TARGETS raio-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(FILES ${CMAKE_SOURCE_DIR}/tools/charts.py DESTINATION ${CMAKE_INSTALL_DATADIR}/raio)

set(raio_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/Raio)
install(EXPORT RaioTargets NAMESPACE Raio:: DESTINATION ${raio_cmake_dir})
set(RAIO_HAS_VULKAN_PACKAGE OFF)
if(TARGET raio_vulkan)
  set(RAIO_HAS_VULKAN_PACKAGE ON)
endif()
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/RaioConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/package/RaioConfig.cmake INSTALL_DESTINATION ${raio_cmake_dir})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/RaioConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/package/RaioConfig.cmake ${CMAKE_BINARY_DIR}/package/RaioConfigVersion.cmake
        DESTINATION ${raio_cmake_dir})

# pkg-config: the libraries are static, so every dependency is a public requirement.
set(raio_pc_libs "-lraio_scenes -lraio_cpu")
set(raio_pc_requires "glm nlohmann_json tbb OpenImageIO tinygltf draco")
if(TARGET raio_vulkan)
  set(raio_pc_libs "-lraio_scenes -lraio_vulkan -lraio_kernels -lraio_cpu")
  string(APPEND raio_pc_requires " vulkan")
endif()
string(APPEND raio_pc_libs " -lraio_engine")
file(RELATIVE_PATH raio_pc_to_prefix "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
string(REGEX REPLACE "/$" "" raio_pc_to_prefix "${raio_pc_to_prefix}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/raio.pc.in ${CMAKE_BINARY_DIR}/package/raio.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/package/raio.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
