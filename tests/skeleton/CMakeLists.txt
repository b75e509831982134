motionsim_add_test(skeleton forward_kinematics_test.cpp joint_map_test.cpp joint_names_test.cpp
                   joint_resolution_test.cpp real_rigs_test.cpp rig_fixtures.cpp)
