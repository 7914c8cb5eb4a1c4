cmake_minimum_required(VERSION 3.18)
project(dhgen VERSION 0.1.0 LANGUAGES C CXX)

option(DHGEN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DHGEN_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" OFF)
option(DHGEN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)
if(DHGEN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(OpenMP REQUIRED)  # workspace maps run on every core (libgomp comes with g++)
find_path(MUSTACHE_INCLUDE_DIR kainjow/mustache.hpp REQUIRED)

# Model files: expressions, loading, validation. No GiNaC here: the runtime uses it too.
add_library(dhgen_model STATIC generator/expr.cpp generator/model.cpp generator/model_loader.cpp
                               generator/sha256.cpp)
target_include_directories(dhgen_model PUBLIC ${PROJECT_SOURCE_DIR}/generator)
target_link_libraries(dhgen_model PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)

# The generator: GiNaC derivation, simplification/CSE, emission through templates/.
file(GLOB GENERATOR_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generator/*.cpp)
list(FILTER GENERATOR_SOURCES EXCLUDE REGEX "/(expr|model|model_loader|sha256)\\.cpp$")
file(GLOB TEMPLATE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/templates/*.mustache)
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/embedded_templates.cpp
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/templates
          -DOUT=${PROJECT_BINARY_DIR}/embedded_templates.cpp
          -P ${PROJECT_SOURCE_DIR}/generator/embed_templates.cmake
  DEPENDS ${TEMPLATE_FILES} ${PROJECT_SOURCE_DIR}/generator/embed_templates.cmake)
add_library(dhgen_generator STATIC ${GENERATOR_SOURCES} ${PROJECT_BINARY_DIR}/embedded_templates.cpp)
target_include_directories(dhgen_generator PUBLIC ${PROJECT_SOURCE_DIR}/generator
                                           PRIVATE ${MUSTACHE_INCLUDE_DIR})
target_compile_definitions(dhgen_generator PRIVATE DHGEN_VERSION="${PROJECT_VERSION}")
target_link_libraries(dhgen_generator PUBLIC dhgen_model PkgConfig::GINAC fmt::fmt)

# Kernels emitted for robots/*.yaml, committed under generated/, compiled in.
file(GLOB GENERATED_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*/*.cpp)
set(DHGEN_BUNDLED "")
foreach(src ${GENERATED_SOURCES})
  get_filename_component(robot ${src} NAME_WE)
  list(APPEND DHGEN_BUNDLED ${robot})
endforeach()
set(REGISTRY_DECLS "")
set(REGISTRY_ENTRIES "")
foreach(robot ${DHGEN_BUNDLED})
  string(APPEND REGISTRY_DECLS "const dhgen_kernel_table* dhgen_${robot}_kernels(void);\n")
  string(APPEND REGISTRY_ENTRIES "    {\"${robot}\", &dhgen_${robot}_kernels},\n")
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/runtime/bundled_registry.cpp.in
               ${PROJECT_BINARY_DIR}/bundled_registry.cpp @ONLY)
add_library(dhgen_generated STATIC ${GENERATED_SOURCES} ${PROJECT_BINARY_DIR}/bundled_registry.cpp)
target_include_directories(dhgen_generated PUBLIC ${PROJECT_SOURCE_DIR}/generated
                                           ${PROJECT_SOURCE_DIR}/runtime)
target_link_libraries(dhgen_generated PUBLIC Eigen3::Eigen)

# The runtime: kernel interface, numeric reference, KDL peer, analyses.
file(GLOB_RECURSE RUNTIME_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/runtime/*.cpp)
add_library(dhgen_runtime STATIC ${RUNTIME_SOURCES})
target_include_directories(dhgen_runtime PUBLIC ${PROJECT_SOURCE_DIR}/runtime
                                         ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(dhgen_runtime PRIVATE DHGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(dhgen_runtime PUBLIC dhgen_model dhgen_generated ${orocos_kdl_LIBRARIES}
                                    ${CMAKE_DL_LIBS} fmt::fmt OpenMP::OpenMP_CXX
                                    nlohmann_json::nlohmann_json PRIVATE dhgen_generator yaml-cpp)

# The command-line program.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/*.cpp)
add_executable(dhgen ${APP_SOURCES})
target_compile_definitions(dhgen PRIVATE DHGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(dhgen PRIVATE dhgen_runtime dhgen_generator CLI11::CLI11
                                    nlohmann_json::nlohmann_json fmt::fmt)

# The build regenerates the bundled robots into the build tree; the test
# `generated_up_to_date` fails if they differ from what is committed under generated/.
file(GLOB BUNDLED_MODELS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/robots/*.yaml)
set(REGEN_DIR ${PROJECT_BINARY_DIR}/regenerated)
set(REGEN_OUTPUTS "")
foreach(model ${BUNDLED_MODELS})
  get_filename_component(robot ${model} NAME_WE)
  set(outs ${REGEN_DIR}/${robot}/${robot}.hpp ${REGEN_DIR}/${robot}/${robot}.cpp)
  add_custom_command(OUTPUT ${outs}
    COMMAND dhgen generate ${model} -o ${REGEN_DIR} --quiet
    DEPENDS dhgen ${model} ${TEMPLATE_FILES}
    COMMENT "Regenerating kernels for ${robot}")
  list(APPEND REGEN_OUTPUTS ${outs})
endforeach()
add_custom_target(regenerate_bundled ALL DEPENDS ${REGEN_OUTPUTS})
# `cmake --build build --target update_generated` copies the regenerated kernels into generated/.
add_custom_target(update_generated
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${REGEN_DIR} ${PROJECT_SOURCE_DIR}/generated
  DEPENDS regenerate_bundled)

if(DHGEN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/test_*.cpp)
  foreach(src ${TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src} ${PROJECT_SOURCE_DIR}/tests/support.cpp)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_compile_definitions(${name} PRIVATE DHGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      DHGEN_BINARY="$<TARGET_FILE:dhgen>" DHGEN_REGEN_DIR="${REGEN_DIR}")
    target_link_libraries(${name} PRIVATE dhgen_runtime dhgen_generator GTest::gtest_main
                                          nlohmann_json::nlohmann_json)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endforeach()
  add_test(NAME generated_up_to_date
    COMMAND ${CMAKE_COMMAND} -DREGEN_DIR=${REGEN_DIR} -DGENERATED_DIR=${PROJECT_SOURCE_DIR}/generated
            -P ${PROJECT_SOURCE_DIR}/tests/compare_generated.cmake)
endif()

if(DHGEN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  foreach(src ${BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE dhgen_runtime benchmark::benchmark)
  endforeach()
endif()
