# motionsim serve, as clients and attackers meet it: a server process per
# suite on a free loopback port, driven with cpp-httplib's client.

# The bounded load client: the CTest suite runs a short version, and
# motionsim_serve_load (run by hand) the 60 s one of docs/serve.md.
add_library(motionsim_serve_load_run STATIC load_run.cpp)
target_include_directories(motionsim_serve_load_run PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(motionsim_serve_load_run PUBLIC httplib::httplib
                                               nlohmann_json::nlohmann_json motionsim_warnings)
add_executable(motionsim_serve_load load_main.cpp)
target_link_libraries(motionsim_serve_load PRIVATE motionsim_serve_load_run)

motionsim_add_test(serve serve_api_test.cpp serve_hostile_test.cpp serve_load_test.cpp
                   server_process.cpp http_client.cpp)
target_link_libraries(motionsim_serve_tests PRIVATE motionsim_serve_load_run)
add_dependencies(motionsim_serve_tests motionsim_cli)
