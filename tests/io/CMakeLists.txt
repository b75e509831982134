motionsim_add_test(io bvh_test.cpp fbx_test.cpp fbx_reference.cpp load_test.cpp)
# The FBX tests read the files' compressed curve arrays themselves (an
# independent check of the Assimp-based reader), which needs zlib.
find_package(ZLIB REQUIRED)
target_link_libraries(motionsim_io_tests PRIVATE ZLIB::ZLIB)
