# A project that uses an installed dhgen as the README shows: its own model file, kernels
# generated at build time, the runtime for a cross-check. Built by run.cmake (ctest cmake_consumer).
cmake_minimum_required(VERSION 3.18)
project(dhgen_consumer LANGUAGES CXX)

set(MODEL "" CACHE FILEPATH "the model file to generate kernels for")
find_package(dhgen REQUIRED)
dhgen_add_kernels(arm_kernels MODEL ${MODEL})
add_executable(consumer main.cpp)
target_compile_definitions(consumer PRIVATE MODEL_FILE="${MODEL}")
target_link_libraries(consumer PRIVATE arm_kernels dhgen::runtime)
