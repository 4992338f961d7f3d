# Embedding tofguard in another program: built against an installed tofguard (scripts/embed.sh):
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.25)
project(tofguard_embed LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(tofguard 0.1 REQUIRED)

add_executable(embed main.cpp)
target_compile_options(embed PRIVATE -Wall -Wextra)
target_link_libraries(embed PRIVATE tofguard::robot)
