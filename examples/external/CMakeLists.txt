# A project of your own built against an installed snakesim (docs/library.md):
#   cmake --install build --prefix P
#   cmake -S examples/external -B ext -DCMAKE_PREFIX_PATH=P && cmake --build ext
#   ext/external_example experiments/demo_serpentine_002.yaml
cmake_minimum_required(VERSION 3.25)
project(snakesim_external_example LANGUAGES CXX)

find_package(snakesim 0.1 CONFIG REQUIRED)

add_executable(external_example main.cpp)
target_link_libraries(external_example PRIVATE snakesim::snakesim)
