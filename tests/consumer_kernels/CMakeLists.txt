# A project that uses only generated kernels: find_package(dhgen COMPONENTS kernels) needs Eigen
# and the dhgen program, nothing of the runtime's dependencies (run.cmake configures it with
# nlohmann_json and KDL disabled). Built by ../consumer/run.cmake (ctest cmake_consumer).
cmake_minimum_required(VERSION 3.18)
project(dhgen_kernels_consumer LANGUAGES CXX)

set(MODEL "" CACHE FILEPATH "the model file to generate kernels for")
find_package(dhgen REQUIRED COMPONENTS kernels)
if(TARGET dhgen::runtime)
  message(FATAL_ERROR "the kernels component brought dhgen::runtime too")
endif()
dhgen_add_kernels(arm_kernels MODEL ${MODEL})
add_executable(kernels_consumer main.cpp)
target_link_libraries(kernels_consumer PRIVATE arm_kernels)
