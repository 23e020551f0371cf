# A project outside the ecodrive tree that uses an installed ecodrive (tests/install).
cmake_minimum_required(VERSION 3.20)
project(ecodrive_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ecodrive 0.1 REQUIRED COMPONENTS safety)
add_executable(certify_one_state certify_one_state.cc)
target_link_libraries(certify_one_state PRIVATE ecodrive::safety)
