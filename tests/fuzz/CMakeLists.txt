# The glTF fuzz target (fuzz_gltf.cpp). fuzz_gltf_replay runs the seed corpus through it on
# every build (a CTest test); with RAIO_FUZZ=ON (clang) fuzz_gltf links libFuzzer to search.
set(RAIO_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(fuzz_gltf_replay fuzz_gltf.cpp fuzz_replay_main.cpp)
target_link_libraries(fuzz_gltf_replay PRIVATE raio_engine raio_cpu)
target_compile_definitions(fuzz_gltf_replay PRIVATE RAIO_FUZZ_ASSETS="${RAIO_FUZZ_DIR}/assets")
add_test(NAME fuzz_corpus_replay COMMAND fuzz_gltf_replay ${RAIO_FUZZ_DIR}/corpus)
set_tests_properties(fuzz_corpus_replay PROPERTIES LABELS fuzz TIMEOUT 300)

if(RAIO_FUZZ)
  add_executable(fuzz_gltf fuzz_gltf.cpp)
  target_link_libraries(fuzz_gltf PRIVATE raio_engine raio_cpu)
  target_compile_definitions(fuzz_gltf PRIVATE RAIO_FUZZ_ASSETS="${RAIO_FUZZ_DIR}/assets")
  target_link_options(fuzz_gltf PRIVATE -fsanitize=fuzzer)
endif()
