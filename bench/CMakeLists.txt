find_package(benchmark REQUIRED)
# The robot files the benchmarks load (data/robots), by their source path: bench/ is not installed.
add_compile_definitions(ARMKIN_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# Every bench/bench_*.cpp is a Google Benchmark program of its own.
file(GLOB ARMKIN_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${ARMKIN_BENCHES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE armkin::armkin benchmark::benchmark benchmark::benchmark_main)
  target_compile_options(${name} PRIVATE ${ARMKIN_WARNINGS})
endforeach()
# bench_rrp times each variant of the RRP batch kernels (src/ik/rrp_batch_kernels.hpp).
target_include_directories(bench_rrp PRIVATE ${PROJECT_SOURCE_DIR}/src)

# armkin_pinocchio_peer: Pinocchio's headers (with the generated config, deprecated and warning
# headers) and its URDF parser, for a source tree `dir` (a function: its variables stay here).
function(armkin_pinocchio_peer dir)
  foreach(name config deprecated warning)
    if(NOT EXISTS ${dir}/cmake/${name}.hh.cmake)
      message(FATAL_ERROR "ARMKIN_PINOCCHIO_DIR=${dir} has no cmake/${name}.hh.cmake: fetch it with "
                          "its submodule (git clone --recursive)")
    endif()
  endforeach()
  file(READ ${dir}/package.xml package)
  string(REGEX MATCH "<version>([0-9]+)\\.([0-9]+)\\.([0-9]+)</version>" version "${package}")
  set(PROJECT_VERSION ${CMAKE_MATCH_1}.${CMAKE_MATCH_2}.${CMAKE_MATCH_3})
  set(PROJECT_VERSION_MAJOR_CONFIG ${CMAKE_MATCH_1})
  set(PROJECT_VERSION_MINOR_CONFIG ${CMAKE_MATCH_2})
  set(PROJECT_VERSION_PATCH_CONFIG ${CMAKE_MATCH_3})
  set(PACKAGE_CPPNAME PINOCCHIO)
  set(generated ${CMAKE_CURRENT_BINARY_DIR}/pinocchio_generated)
  foreach(name deprecated warning)
    configure_file(${dir}/cmake/${name}.hh.cmake ${generated}/pinocchio/${name}.hpp @ONLY)
  endforeach()
  # config.hpp of the core and of the parsers (Pinocchio's src/CMakeLists.txt, PINOCCHIO_CONFIG).
  foreach(part "" parsers)
    string(TOUPPER "PINOCCHIO_${part}" LIBRARY_NAME)
    string(REGEX REPLACE "_$" "" LIBRARY_NAME ${LIBRARY_NAME})
    string(REGEX REPLACE "_$" "" EXPORT_SYMBOL "pinocchio_${part}")
    set(EXPORT_SYMBOL ${EXPORT_SYMBOL}_EXPORTS)
    configure_file(${dir}/cmake/config.hh.cmake ${generated}/pinocchio/${part}/config.hpp @ONLY)
  endforeach()
  find_package(Boost REQUIRED)
  add_library(armkin_pinocchio_peer STATIC ${dir}/src/parsers/urdf/model.cpp
                                           ${dir}/src/parsers/urdf/utils.cpp)
  target_include_directories(armkin_pinocchio_peer SYSTEM PUBLIC ${generated} ${dir}/include)
  # urdfdom 3: std::shared_ptr and its own pointer typedefs (as Pinocchio's CMake sets for > 0.4.2).
  target_compile_definitions(armkin_pinocchio_peer PUBLIC PINOCCHIO_WITH_URDFDOM
                             PINOCCHIO_URDFDOM_TYPEDEF_SHARED_PTR PINOCCHIO_URDFDOM_USE_STD_SHARED_PTR)
  target_link_libraries(armkin_pinocchio_peer PUBLIC Eigen3::Eigen Boost::boost urdfdom::urdfdom_model)
  target_compile_options(armkin_pinocchio_peer PRIVATE -w)
endfunction()

# ik_eval: NumericIk against KDL's NR_JL and LMA on the same targets (needs the KDL oracle).
if(TARGET armkin_kdl_oracle)
  add_executable(ik_eval ik_eval.cpp)
  target_link_libraries(ik_eval PRIVATE armkin::armkin armkin_kdl_oracle fmt::fmt CLI11::CLI11)
  target_compile_options(ik_eval PRIVATE ${ARMKIN_WARNINGS})
endif()

# compare_kdl: FK and Jacobian of armkin and KDL on the same chains, one run, with ratios.
if(TARGET armkin_kdl_oracle)
  add_executable(compare_kdl compare_kdl.cpp)
  target_link_libraries(compare_kdl PRIVATE armkin::armkin armkin_kdl_oracle benchmark::benchmark
                                            fmt::fmt)
  target_compile_options(compare_kdl PRIVATE ${ARMKIN_WARNINGS})
endif()

# dynamics_kdl: inverse dynamics, mass matrix and forward dynamics of armkin and KDL, one run.
if(TARGET armkin_kdl_oracle)
  add_executable(dynamics_kdl dynamics_kdl.cpp)
  target_link_libraries(dynamics_kdl PRIVATE armkin::armkin armkin_kdl_oracle benchmark::benchmark
                                             benchmark::benchmark_main)
  target_compile_options(dynamics_kdl PRIVATE ${ARMKIN_WARNINGS})
  # Pinocchio's RNEA, CRBA and ABA in the same run: an optional peer, header-only but for its URDF
  # parser, from a source tree the user fetched with its cmake submodule (git clone --recursive
  # of stack-of-tasks/pinocchio; -DARMKIN_PINOCCHIO_DIR=<checkout>), never vendored. Its three
  # generated headers come from that submodule's templates, as Pinocchio's own CMake makes them.
  set(ARMKIN_PINOCCHIO_DIR "" CACHE PATH "Pinocchio source tree for bench/dynamics_kdl (optional)")
  if(ARMKIN_PINOCCHIO_DIR)
    armkin_pinocchio_peer(${ARMKIN_PINOCCHIO_DIR})
    target_link_libraries(dynamics_kdl PRIVATE armkin_pinocchio_peer)
    target_compile_definitions(dynamics_kdl PRIVATE ARMKIN_HAVE_PINOCCHIO=1)
  endif()
endif()

# compare_analytic: the 6R closed forms against the numerical solver and KDL LMA, one run.
if(TARGET armkin_kdl_oracle)
  add_executable(compare_analytic compare_analytic.cpp)
  target_link_libraries(compare_analytic PRIVATE armkin::armkin armkin_kdl_oracle
                                                 benchmark::benchmark benchmark::benchmark_main)
  target_compile_options(compare_analytic PRIVATE ${ARMKIN_WARNINGS})
  # EAIK's C++ solver in the same run, an optional peer built from a source tree the user fetched
  # with its ik-geo submodule (git clone --recursive; -DARMKIN_EAIK_DIR=<checkout>), not vendored.
  set(ARMKIN_EAIK_DIR "" CACHE PATH "EAIK source tree for bench/compare_analytic (optional)")
  if(ARMKIN_EAIK_DIR)
    file(GLOB ARMKIN_EAIK_SOURCES ${ARMKIN_EAIK_DIR}/CPP/src/*.cpp ${ARMKIN_EAIK_DIR}/CPP/src/IK/*.cpp
         ${ARMKIN_EAIK_DIR}/CPP/src/IK/utils/*.cpp ${ARMKIN_EAIK_DIR}/CPP/src/utils/*.cpp
         ${ARMKIN_EAIK_DIR}/CPP/external/ik-geo/cpp/subproblems/*.cpp)
    if(NOT ARMKIN_EAIK_SOURCES)
      message(FATAL_ERROR "ARMKIN_EAIK_DIR=${ARMKIN_EAIK_DIR} has no CPP/src/*.cpp")
    endif()
    add_library(armkin_eaik_peer STATIC ${ARMKIN_EAIK_SOURCES})
    set(eaik ${ARMKIN_EAIK_DIR}/CPP)
    target_include_directories(armkin_eaik_peer SYSTEM PUBLIC ${eaik}/src ${eaik}/src/utils
                               ${eaik}/src/IK ${eaik}/src/IK/utils ${eaik}/external/ik-geo/cpp/subproblems)
    target_link_libraries(armkin_eaik_peer PUBLIC Eigen3::Eigen)
    target_compile_options(armkin_eaik_peer PRIVATE -w)
    target_link_libraries(compare_analytic PRIVATE armkin_eaik_peer)
    target_compile_definitions(compare_analytic PRIVATE ARMKIN_HAVE_EAIK=1)
  endif()
endif()

# compare_ruckig: the jerk-limited plan against Ruckig's, one run. Ruckig is an optional peer,
# built from a source tree the user fetched (-DARMKIN_RUCKIG_DIR=<checkout>), never vendored.
set(ARMKIN_RUCKIG_DIR "" CACHE PATH "Ruckig source tree for bench/compare_ruckig (optional)")
if(ARMKIN_RUCKIG_DIR)
  file(GLOB ARMKIN_RUCKIG_SOURCES ${ARMKIN_RUCKIG_DIR}/src/ruckig/*.cpp)
  list(FILTER ARMKIN_RUCKIG_SOURCES EXCLUDE REGEX "cloud_client")
  if(NOT ARMKIN_RUCKIG_SOURCES)
    message(FATAL_ERROR "ARMKIN_RUCKIG_DIR=${ARMKIN_RUCKIG_DIR} has no src/ruckig/*.cpp")
  endif()
  add_library(armkin_ruckig_peer STATIC ${ARMKIN_RUCKIG_SOURCES})
  target_include_directories(armkin_ruckig_peer SYSTEM PUBLIC ${ARMKIN_RUCKIG_DIR}/include)
  target_compile_features(armkin_ruckig_peer PUBLIC cxx_std_20)
  add_executable(compare_ruckig compare_ruckig.cpp)
  target_link_libraries(compare_ruckig PRIVATE armkin::armkin armkin_ruckig_peer
                                               benchmark::benchmark benchmark::benchmark_main)
  target_compile_options(compare_ruckig PRIVATE ${ARMKIN_WARNINGS})
endif()
