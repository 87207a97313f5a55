# A project of its own that uses an installed armkin: configure it with the install prefix on
# CMAKE_PREFIX_PATH, e.g.
#   cmake --install build --prefix /tmp/armkin-prefix
#   cmake -S examples/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/tmp/armkin-prefix
#   cmake --build /tmp/consumer && /tmp/consumer/consumer data/robots/ur5.urdf
# (or nothing but `cmake -S examples/consumer -B /tmp/consumer` once the .deb is installed).
# The tests build and run it against an install in the build tree (cmake/test_consumer.cmake).
cmake_minimum_required(VERSION 3.22)
project(armkin_consumer LANGUAGES CXX)

find_package(armkin 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE armkin::armkin)
