# libFuzzer programs fuzz_<target> for every target of fuzz_targets.hpp (clang only; the top-level
# CMakeLists instruments the whole build with -fsanitize=fuzzer-no-link,address,undefined when
# ARMKIN_BUILD_FUZZ is ON). scripts/fuzz.sh builds and runs them.
include(${CMAKE_CURRENT_SOURCE_DIR}/entry_sources.cmake)
add_library(armkin_fuzz_entry STATIC ${ARMKIN_FUZZ_ENTRY_SOURCES})
target_link_libraries(armkin_fuzz_entry PUBLIC armkin::armkin armkin_cli_core fmt::fmt
                                               nlohmann_json::nlohmann_json)
target_compile_options(armkin_fuzz_entry PRIVATE ${ARMKIN_WARNINGS})

foreach(name urdf dh csv rrp_ik numeric_ik analytic_ik api urdf_tree http)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/libfuzzer_main.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE ARMKIN_FUZZ_TARGET=fuzz_${name})
  target_link_libraries(fuzz_${name} PRIVATE armkin_fuzz_entry)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_options(fuzz_${name} PRIVATE ${ARMKIN_WARNINGS})
endforeach()
