# urdfdom (Debian liburdfdom-dev): the URDF parser behind armkin's URDF loader. Its config lives
# in <libdir>/urdfdom/cmake and brings urdfdom_headers and console_bridge (whose output handler
# the loader swaps to capture urdfdom's messages). Linked PRIVATE into the armkin library.
find_package(urdfdom REQUIRED CONFIG)
if(NOT TARGET urdfdom::urdfdom_model)
  message(FATAL_ERROR "urdfdom was found but defines no urdfdom::urdfdom_model target")
endif()
