motionsim_add_test(io bvh_test.cpp fbx_test.cpp fbx_ascii_test.cpp fbx_reference.cpp load_test.cpp)
# The FBX tests read the files' compressed curve arrays themselves (the
# independent reference reader), which needs zlib.
find_package(ZLIB REQUIRED)
target_link_libraries(motionsim_io_tests PRIVATE ZLIB::ZLIB)

# The one comparison with the FBX path the library had before its own
# reader: Assimp is a test-only dependency. Without it the test reports a
# skip (a failure under CI=true).
find_package(assimp 5.2 QUIET)
add_executable(motionsim_io_assimp_tests fbx_assimp_test.cpp)
target_link_libraries(motionsim_io_assimp_tests PRIVATE motionsim_test_support)
target_include_directories(motionsim_io_assimp_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
if(assimp_FOUND)
  target_sources(motionsim_io_assimp_tests PRIVATE assimp_reference.cpp)
  target_link_libraries(motionsim_io_assimp_tests PRIVATE assimp::assimp)
  target_compile_definitions(motionsim_io_assimp_tests PRIVATE MOTIONSIM_HAVE_ASSIMP=1)
else()
  message(STATUS "Assimp not found: the FBX comparison with the former Assimp path will be skipped")
  target_compile_definitions(motionsim_io_assimp_tests PRIVATE MOTIONSIM_HAVE_ASSIMP=0)
endif()
gtest_discover_tests(motionsim_io_assimp_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS io)
