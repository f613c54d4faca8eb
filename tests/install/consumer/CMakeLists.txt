# A project outside libptv that uses the installed library, as a user would:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<libptv install prefix>
cmake_minimum_required(VERSION 3.20)
project(ptv_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(libptv 0.1 CONFIG REQUIRED)
add_executable(ptv_consumer main.cpp)
target_link_libraries(ptv_consumer PRIVATE ptv::pipeline ptv::dem)
