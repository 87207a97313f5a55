# Install rules, in the components the Debian package (cmake/package.cmake) is made of:
#   library  libarmkin, include/armkin, the CMake package armkin::armkin (lib/cmake/armkin)
#   cli      bin/armkin, the viewer page (share/armkin/viewer), the robot files (share/armkin/robots)
#   python   the armkin package for the interpreter (python/CMakeLists.txt)
# Nothing installed holds a path of the build or source tree: `armkin serve` finds its page
# relative to its own executable (<prefix>/bin/../share/armkin/viewer).
include(CMakePackageConfigHelpers)
# `make install` and cpack install what was built and build nothing themselves (the package test
# would otherwise build every target of the tree; scripts/test.sh has built them all before).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

set(ARMKIN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/armkin)
install(TARGETS armkin EXPORT armkinTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT library
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT library
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT library
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/armkin DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT library FILES_MATCHING PATTERN "*.hpp")
install(EXPORT armkinTargets NAMESPACE armkin:: DESTINATION ${ARMKIN_CMAKE_DIR}
        COMPONENT library)

# A static libarmkin carries its private dependencies (fmt, urdfdom) into the consumer's link;
# the config then finds them too. A shared one needs only what its headers use.
get_target_property(ARMKIN_LIBRARY_TYPE armkin TYPE)
if(ARMKIN_LIBRARY_TYPE STREQUAL "STATIC_LIBRARY")
  set(ARMKIN_STATIC_LIBRARY ON)
else()
  set(ARMKIN_STATIC_LIBRARY OFF)
endif()
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/armkinConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/armkinConfig.cmake
                              INSTALL_DESTINATION ${ARMKIN_CMAKE_DIR})
# 0.x: a minor version may break the API, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/armkinConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/armkinConfig.cmake
              ${PROJECT_BINARY_DIR}/armkinConfigVersion.cmake
        DESTINATION ${ARMKIN_CMAKE_DIR} COMPONENT library)

if(ARMKIN_BUILD_CLI)
  install(TARGETS armkin_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
  # The page as the build copied it next to the binary (armkin_viewer), three.js included.
  install(DIRECTORY ${PROJECT_BINARY_DIR}/viewer/ DESTINATION ${CMAKE_INSTALL_DATADIR}/armkin/viewer
          COMPONENT cli)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/robots DESTINATION ${CMAKE_INSTALL_DATADIR}/armkin
          COMPONENT cli)
  if(EXISTS ${PROJECT_SOURCE_DIR}/examples/data)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/data
            DESTINATION ${CMAKE_INSTALL_DATADIR}/armkin/examples COMPONENT cli)
  endif()
endif()

# The CMake package and the Debian package (cmake/test_install.cmake): `cmake --install` into
# the build tree, then `cpack -G DEB` unpacked into a throw-away root; against each, the armkin
# command and examples/consumer (find_package(armkin)) built and run. ~30 s each, most of it
# compiling the consumer. package.deb needs dpkg-deb and cpack (dpkg-dev for dpkg-shlibdeps).
if(ARMKIN_BUILD_TESTS)
  set(ARMKIN_INSTALL_TEST_ARGS -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
      -DCXX=${CMAKE_CXX_COMPILER})
  if(ARMKIN_BUILD_PYTHON)
    list(APPEND ARMKIN_INSTALL_TEST_ARGS -DPYTHON=${Python3_EXECUTABLE})
  endif()
  add_test(NAME install.consumer
           COMMAND ${CMAKE_COMMAND} -DMODE=install -DWORK=${PROJECT_BINARY_DIR}/test-install
                   ${ARMKIN_INSTALL_TEST_ARGS} -P ${PROJECT_SOURCE_DIR}/cmake/test_install.cmake)
  find_program(ARMKIN_DPKG_DEB dpkg-deb)
  if(ARMKIN_DPKG_DEB)
    add_test(NAME package.deb
             COMMAND ${CMAKE_COMMAND} -DMODE=deb -DWORK=${PROJECT_BINARY_DIR}/test-deb
                     ${ARMKIN_INSTALL_TEST_ARGS} -P ${PROJECT_SOURCE_DIR}/cmake/test_install.cmake)
  else()
    add_test(NAME package.deb COMMAND sh -c "echo 'SKIP: dpkg-deb not found'; exit 77")
  endif()
  set_tests_properties(install.consumer package.deb PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
