# The KDL oracle: orocos-kdl (liborocos-kdl-dev) and kdl_parser (libkdl-parser-dev), a test and
# bench dependency only. kdl_parser's CMake config is catkin-style and its pkg-config file needs
# ROS packages (pluginlib) that Debian does not ship with it, so both are found by hand here:
# headers and libraries, wrapped in the INTERFACE target `armkin_kdl_oracle`, which also defines
# ARMKIN_HAVE_KDL=1 for the code that links it.
find_path(ARMKIN_KDL_INCLUDE_DIR kdl/chain.hpp)
find_path(ARMKIN_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
find_path(ARMKIN_TINYXML2_INCLUDE_DIR tinyxml2.h)
find_library(ARMKIN_KDL_LIBRARY NAMES orocos-kdl)
find_library(ARMKIN_KDL_PARSER_LIBRARY NAMES kdl_parser)

set(_armkin_kdl_vars ARMKIN_KDL_INCLUDE_DIR ARMKIN_KDL_PARSER_INCLUDE_DIR
    ARMKIN_TINYXML2_INCLUDE_DIR ARMKIN_KDL_LIBRARY ARMKIN_KDL_PARSER_LIBRARY)
set(_armkin_kdl_missing "")
foreach(_var ${_armkin_kdl_vars})
  if(NOT ${_var})
    list(APPEND _armkin_kdl_missing ${_var})
  endif()
endforeach()

# Missing KDL is not an error: the KDL oracle tests skip (and say why), the KDL benchmarks are
# not built.
if(_armkin_kdl_missing)
  message(WARNING "armkin: KDL not found (${_armkin_kdl_missing}): the KDL oracle tests will skip "
                  "and the KDL benchmarks are not built. Install liborocos-kdl-dev and "
                  "libkdl-parser-dev for them, or configure with -DARMKIN_WITH_KDL=OFF.")
  return()
endif()

add_library(armkin_kdl_oracle INTERFACE)
target_include_directories(armkin_kdl_oracle SYSTEM INTERFACE
  ${ARMKIN_KDL_INCLUDE_DIR} ${ARMKIN_KDL_PARSER_INCLUDE_DIR} ${ARMKIN_TINYXML2_INCLUDE_DIR})
# kdl_parser.hpp includes urdf_model/model.h (urdfdom_headers) for treeFromUrdfModel.
target_link_libraries(armkin_kdl_oracle INTERFACE
  ${ARMKIN_KDL_PARSER_LIBRARY} ${ARMKIN_KDL_LIBRARY} urdfdom::urdfdom_model Eigen3::Eigen)
target_compile_definitions(armkin_kdl_oracle INTERFACE ARMKIN_HAVE_KDL=1)
message(STATUS "armkin: KDL oracle from ${ARMKIN_KDL_LIBRARY} and ${ARMKIN_KDL_PARSER_LIBRARY}")
