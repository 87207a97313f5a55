# Every examples/NN_name.cpp is built and run by ctest.
file(GLOB ARMKIN_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(source ${ARMKIN_EXAMPLES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(example_${name} ${source})
  target_link_libraries(example_${name} PRIVATE armkin::armkin)
  target_compile_options(example_${name} PRIVATE ${ARMKIN_WARNINGS})
  add_test(NAME example.${name} COMMAND example_${name})
endforeach()
