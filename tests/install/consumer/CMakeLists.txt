# A project outside railvib that uses its installed libraries: find_package(railvib) and one
# target (tests/install/install_and_consume.cmake builds and runs it against `cmake --install`).
cmake_minimum_required(VERSION 3.25)
project(railvib_consumer LANGUAGES CXX)
find_package(railvib 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE railvib::pipeline)
target_compile_features(consumer PRIVATE cxx_std_20)
