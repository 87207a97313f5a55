find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary of every tests/test_*.cpp; each TEST becomes its own ctest entry.
file(GLOB ARMKIN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(armkin_tests ${ARMKIN_TEST_SOURCES})
target_link_libraries(armkin_tests PRIVATE armkin::armkin fmt::fmt nlohmann_json::nlohmann_json
                                           GTest::gtest GTest::gtest_main)
target_compile_options(armkin_tests PRIVATE ${ARMKIN_WARNINGS})
target_include_directories(armkin_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)  # internal headers
target_compile_definitions(armkin_tests PRIVATE
  ARMKIN_CLI="$<TARGET_FILE:armkin_cli>"
  ARMKIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(armkin_tests armkin_cli)
gtest_discover_tests(armkin_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
