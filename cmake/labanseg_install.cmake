# `cmake --install`: headers, libraries and the CMake package config, so that an engine's build
# finds labanseg with find_package(labanseg) and links labanseg::runtime (static, C++17) and
# labanseg::plugin (liblabanseg.so, C99 header). tests/plugin/install_consumer.sh checks it.
# The editor, its panels and the authoring library are not installed.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(LABANSEG_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/labanseg")

install(TARGETS labanseg_runtime EXPORT labanseg-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY "${PROJECT_SOURCE_DIR}/runtime/include/labanseg" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(LABANSEG_INSTALLED_PLUGIN OFF)
if(TARGET labanseg_plugin)
  set(LABANSEG_INSTALLED_PLUGIN ON)
  install(TARGETS labanseg_plugin EXPORT labanseg-targets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
          PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/labanseg)
endif()
install(EXPORT labanseg-targets NAMESPACE labanseg:: DESTINATION ${LABANSEG_INSTALL_CMAKEDIR})
configure_package_config_file("${PROJECT_SOURCE_DIR}/plugin/cmake/labanseg-config.cmake.in"
  "${PROJECT_BINARY_DIR}/labanseg-config.cmake" INSTALL_DESTINATION ${LABANSEG_INSTALL_CMAKEDIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/labanseg-config-version.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/labanseg-config.cmake" "${PROJECT_BINARY_DIR}/labanseg-config-version.cmake"
        DESTINATION ${LABANSEG_INSTALL_CMAKEDIR})
