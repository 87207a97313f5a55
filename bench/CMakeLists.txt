find_package(benchmark REQUIRED)

# Every bench/bench_*.cpp is a Google Benchmark program of its own.
file(GLOB ARMKIN_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${ARMKIN_BENCHES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE armkin::armkin benchmark::benchmark benchmark::benchmark_main)
  target_compile_options(${name} PRIVATE ${ARMKIN_WARNINGS})
endforeach()
