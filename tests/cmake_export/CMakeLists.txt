# An outside project using an installed vfa: find_package + vfa::vfa, nothing else.
cmake_minimum_required(VERSION 3.22)
project(vfa_consumer LANGUAGES CXX)
find_package(vfa 0.1 REQUIRED)
add_executable(vfa_consumer main.cc)
target_link_libraries(vfa_consumer PRIVATE vfa::vfa)
