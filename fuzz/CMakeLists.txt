# libFuzzer targets (configure with -DMOTIONSIM_FUZZ=ON and clang; see
# scripts/fuzz.sh). The library itself gets coverage instrumentation from
# CMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link,address,undefined given on the
# command line, so no flags are forced onto targets defined elsewhere.

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MOTIONSIM_FUZZ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

# motionsim_add_fuzzer(<name>): fuzz/<name>.cpp linked against the library.
function(motionsim_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE motionsim motionsim_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                                         -fno-omit-frame-pointer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

motionsim_add_fuzzer(fuzz_bvh)
motionsim_add_fuzzer(fuzz_joint_map)
motionsim_add_fuzzer(fuzz_joint_resolver)
motionsim_add_fuzzer(fuzz_fbx)
motionsim_add_fuzzer(fuzz_fbx_ascii)
motionsim_add_fuzzer(fuzz_index)
# The harness repairs checksums with the library's private format constants.
target_include_directories(fuzz_index PRIVATE ${PROJECT_SOURCE_DIR}/src)
