# A minimal project using an installed catlas (built by the `install` test).
cmake_minimum_required(VERSION 3.16)
project(catlas_consumer LANGUAGES CXX)

find_package(catlas 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE catlas::catlas)
