# Every kernels/*.comp becomes SPIR-V at build time (depfile-tracked, spirv-val checked) and is
# embedded in raio_kernels as a uint32 array; nothing binary is committed.
find_program(SPIRV_VAL spirv-val REQUIRED)

add_library(raio_kernel_headers INTERFACE)
target_include_directories(raio_kernel_headers INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(raio_kernel_headers INTERFACE glm::glm)

file(GLOB RAIO_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.comp)
set(spv_dir ${CMAKE_CURRENT_BINARY_DIR}/spv)
set(embedded)
foreach(src ${RAIO_KERNEL_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  set(spv ${spv_dir}/${name}.spv)
  set(cpp ${spv_dir}/${name}_spv.cpp)
  add_custom_command(
    OUTPUT ${spv}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${spv_dir}
    COMMAND Vulkan::glslangValidator -V --target-env vulkan1.2 -Os --quiet
            -I${CMAKE_CURRENT_SOURCE_DIR} --depfile ${spv}.d -o ${spv} ${src}
    COMMAND ${SPIRV_VAL} --target-env vulkan1.2 --scalar-block-layout ${spv}
    DEPENDS ${src}
    DEPFILE ${spv}.d
    COMMENT "glslang ${name}.comp"
    VERBATIM)
  add_custom_command(
    OUTPUT ${cpp}
    COMMAND ${CMAKE_COMMAND} -DSPV=${spv} -DCPP=${cpp} -DNAME=${name}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_spirv.cmake
    DEPENDS ${spv} ${CMAKE_CURRENT_SOURCE_DIR}/embed_spirv.cmake
    VERBATIM)
  list(APPEND embedded ${cpp})
  list(APPEND kernel_names ${name})
endforeach()

set(registry ${spv_dir}/kernel_registry.cpp)
set(decls "")
set(entries "")
foreach(name ${kernel_names})
  string(APPEND decls "extern const std::uint32_t raio_spv_${name}[];\nextern const std::size_t raio_spv_${name}_words;\n")
  string(APPEND entries "    {\"${name}\", {raio_spv_${name}, raio_spv_${name}_words}},\n")
endforeach()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/kernel_registry.cpp.in ${registry} @ONLY)

add_library(raio_kernels STATIC ${embedded} ${registry})
target_include_directories(raio_kernels PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(raio_kernels PUBLIC raio_kernel_headers)
