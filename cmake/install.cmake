# Install rule with an exported CMake package: find_package(motionsim CONFIG).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS motionsim motionsim_cli motionsim_serve EXPORT motionsimTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/motionsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/motionsim/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/motionsim)
install(EXPORT motionsimTargets NAMESPACE motionsim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motionsim)

configure_package_config_file(cmake/motionsimConfig.cmake.in
  ${PROJECT_BINARY_DIR}/motionsimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motionsim)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/motionsimConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/motionsimConfig.cmake ${PROJECT_BINARY_DIR}/motionsimConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motionsim)
