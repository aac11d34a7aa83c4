cmake_minimum_required(VERSION 3.20)
project(casmf_consumer LANGUAGES CXX)
# A C++17 host code: the installed headers must compile as C++17 (main.cpp checks the standard).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
find_package(casmf REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE casmf::casmf)
