# `cpack -G DEB` in the build folder: one armkin_<version>_<arch>.deb holding every component of
# cmake/install.cmake (the Python module when ARMKIN_BUILD_PYTHON is ON) under /usr. Run-time
# dependencies of the binaries come from dpkg-shlibdeps (dpkg-dev); the headers and the CMake
# package add the -dev packages a consumer compiles and links against.
set(CPACK_PACKAGE_NAME armkin)
set(CPACK_PACKAGE_VENDOR "armkin")
set(CPACK_PACKAGE_CONTACT "armkin maintainers <armkin@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Robot-arm kinematics: C++20 library, armkin command, viewer")
set(CPACK_PACKAGE_DESCRIPTION
    "FK, Jacobians and inverse kinematics of serial arms (built-in models, URDF, DH tables): "
    "the armkin C++ library with its headers and CMake package (find_package(armkin)), the "
    "armkin command and its web viewer, and the armkin Python module for Debian's python3.")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_GROUPING ALL_COMPONENTS_IN_ONE)
set(CPACK_COMPONENTS_ALL library)
if(ARMKIN_BUILD_CLI)
  list(APPEND CPACK_COMPONENTS_ALL cli)
endif()
if(ARMKIN_BUILD_PYTHON)
  list(APPEND CPACK_COMPONENTS_ALL python_system)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(ARMKIN_DEB_DEPENDS "libeigen3-dev (>= 3.4)")
if(ARMKIN_STATIC_LIBRARY)
  string(APPEND ARMKIN_DEB_DEPENDS ", libfmt-dev, liburdfdom-dev")
endif()
if(ARMKIN_BUILD_PYTHON)
  # The extension is built for this interpreter's minor version (its file name says which).
  # (ARMKIN_PYTHON_VERSION: major.minor, set by python/CMakeLists.txt).
  string(REPLACE "." ";" ARMKIN_PYTHON_VERSION_PARTS "${ARMKIN_PYTHON_VERSION}")
  list(GET ARMKIN_PYTHON_VERSION_PARTS 0 ARMKIN_PYTHON_MAJOR)
  list(GET ARMKIN_PYTHON_VERSION_PARTS 1 ARMKIN_PYTHON_MINOR)
  math(EXPR ARMKIN_PYTHON_NEXT_MINOR "${ARMKIN_PYTHON_MINOR} + 1")
  string(APPEND ARMKIN_DEB_DEPENDS ", python3 (>= ${ARMKIN_PYTHON_VERSION})"
         ", python3 (<< ${ARMKIN_PYTHON_MAJOR}.${ARMKIN_PYTHON_NEXT_MINOR}), python3-numpy")
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${ARMKIN_DEB_DEPENDS}")
include(CPack)
