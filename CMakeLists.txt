cmake_minimum_required(VERSION 3.18)
project(dhgen VERSION 0.1.0 LANGUAGES C CXX)

option(DHGEN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DHGEN_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" OFF)
option(DHGEN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DHGEN_BUILD_FUZZERS "Build the libFuzzer harness tests/fuzz/ (needs CXX=clang++)" OFF)
option(DHGEN_BUILD_PYTHON "Build the Python module python/ (and run its tests)" ON)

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
  # Allocate as the unsanitized libraries dhgen links do (KDL solvers are freed in dhgen code).
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  # The test programs and the command line only drive the libraries under test: -O0 suffices.
  set(DHGEN_DRIVER_OPTIONS -O0)
endif()
if(DHGEN_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DHGEN_BUILD_FUZZERS needs clang: configure with CXX=clang++ CC=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# Sanitizer settings for everything the suite runs (tests, and dhgen at build time): libcln
# keeps a small allocation until exit, which LeakSanitizer would report in every program.
set(DHGEN_SANITIZER_ENV
    "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0"
    "ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)  # dhgen optimise (libnlopt-cxx-dev)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(OpenMP REQUIRED)  # maps and placement sweeps run on every core (libgomp comes with g++)
find_path(MUSTACHE_INCLUDE_DIR kainjow/mustache.hpp REQUIRED)

# The kernel ABI (templates/abi/): the C entry-point table and the sines and cosines, the
# headers every generated source is made of (embedded in it verbatim) and the runtime loads by.
set(DHGEN_ABI_HEADERS ${PROJECT_SOURCE_DIR}/templates/abi/kernel_abi.h
                      ${PROJECT_SOURCE_DIR}/templates/abi/kernel_sincos.h
                      ${PROJECT_SOURCE_DIR}/templates/abi/kernel_batch.h
                      ${PROJECT_SOURCE_DIR}/templates/abi/kernel_ik.h)
add_library(dhgen_abi INTERFACE)
target_include_directories(dhgen_abi INTERFACE ${PROJECT_SOURCE_DIR}/templates/abi)

# Macros of the headers generated kernels include: names a model may not use.
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/reserved_macros.cpp
  COMMAND ${CMAKE_CXX_COMPILER} -x c++ -std=c++17 -dM -E
          "-I$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,;-I>"
          -I${PROJECT_SOURCE_DIR}/templates/abi ${PROJECT_SOURCE_DIR}/generator/kernel_headers.hpp
          -o ${PROJECT_BINARY_DIR}/kernel_header_macros.txt
  COMMAND ${CMAKE_COMMAND} -DDUMP=${PROJECT_BINARY_DIR}/kernel_header_macros.txt
          -DOUT=${PROJECT_BINARY_DIR}/reserved_macros.cpp
          -P ${PROJECT_SOURCE_DIR}/generator/reserved_macros.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/generator/kernel_headers.hpp ${DHGEN_ABI_HEADERS}
          ${PROJECT_SOURCE_DIR}/generator/reserved_macros.cmake
  COMMAND_EXPAND_LISTS)

# The model library (generator/model/): expressions, loading, validation; sha256, all-or-nothing
# file writing (files.hpp), the base parameters' rank test, the version. No GiNaC here: the
# runtime uses it too.
file(GLOB MODEL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generator/model/*.cpp)
add_library(dhgen_model STATIC ${MODEL_SOURCES} ${PROJECT_BINARY_DIR}/reserved_macros.cpp)
target_include_directories(dhgen_model PUBLIC ${PROJECT_SOURCE_DIR}/generator/model)
target_compile_definitions(dhgen_model PRIVATE DHGEN_VERSION="${PROJECT_VERSION}")
target_link_libraries(dhgen_model PUBLIC Eigen3::Eigen PRIVATE dhgen_abi yaml-cpp fmt::fmt)  # dhgen_abi: ik_subchain.hpp
if(DHGEN_SANITIZE)
  # Its users (tests/consumer) need the sanitizers too: Eigen allocates differently under ASan.
  target_link_options(dhgen_model INTERFACE -fsanitize=address,undefined)
  target_compile_options(dhgen_model INTERFACE $<INSTALL_INTERFACE:-fsanitize=address,undefined>
                                               $<INSTALL_INTERFACE:-fno-omit-frame-pointer>)
  target_compile_definitions(dhgen_model INTERFACE
                             $<INSTALL_INTERFACE:EIGEN_MALLOC_ALREADY_ALIGNED=1>)
endif()

# The generator: GiNaC derivation, simplification/CSE, emission through templates/.
file(GLOB GENERATOR_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generator/*.cpp)
file(GLOB TEMPLATE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/templates/*.mustache)
# Embedded in every generated header (kernel_abi.h) and source (kernel_sincos.h, kernel_batch.h;
# kernel_ik.h where the arm has closed-form inverse kinematics).
list(APPEND TEMPLATE_FILES ${DHGEN_ABI_HEADERS})
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/embedded_templates.cpp
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/templates
          -DOUT=${PROJECT_BINARY_DIR}/embedded_templates.cpp
          -DABI=${PROJECT_SOURCE_DIR}/templates/abi/kernel_abi.h
          -DSINCOS=${PROJECT_SOURCE_DIR}/templates/abi/kernel_sincos.h
          -DBATCH=${PROJECT_SOURCE_DIR}/templates/abi/kernel_batch.h
          -DIK=${PROJECT_SOURCE_DIR}/templates/abi/kernel_ik.h
          -P ${PROJECT_SOURCE_DIR}/generator/embed_templates.cmake
  DEPENDS ${TEMPLATE_FILES} ${PROJECT_SOURCE_DIR}/generator/embed_templates.cmake)
# The build id (version.hpp): the sha256 of everything that decides what a kernel library
# compiled on demand holds, computed whenever one of these files changes: the generator (and
# its model library), the templates and ABI headers, and the flags the kernel cache compiles
# with (runtime/jit/compile_flags.hpp, the only file of the runtime that decides it).
file(GLOB_RECURSE BUILD_ID_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generator/*.cpp
     ${PROJECT_SOURCE_DIR}/generator/*.hpp ${PROJECT_SOURCE_DIR}/generator/*.cmake)
list(APPEND BUILD_ID_FILES ${TEMPLATE_FILES} ${PROJECT_SOURCE_DIR}/runtime/jit/compile_flags.hpp)
string(REPLACE ";" "|" BUILD_ID_LIST "${BUILD_ID_FILES}")
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/build_id.cpp
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} "-DFILES=${BUILD_ID_LIST}"
          "-DEXTRA=dhgen ${PROJECT_VERSION}, GiNaC ${GINAC_VERSION}"
          -DOUT=${PROJECT_BINARY_DIR}/build_id.cpp -P ${PROJECT_SOURCE_DIR}/generator/build_id.cmake
  DEPENDS ${BUILD_ID_FILES} VERBATIM)
target_sources(dhgen_model PRIVATE ${PROJECT_BINARY_DIR}/build_id.cpp)  # version.hpp
add_library(dhgen_generator STATIC ${GENERATOR_SOURCES} ${PROJECT_BINARY_DIR}/embedded_templates.cpp)
target_include_directories(dhgen_generator PUBLIC ${PROJECT_SOURCE_DIR}/generator
                                           PRIVATE ${MUSTACHE_INCLUDE_DIR})
target_link_libraries(dhgen_generator PUBLIC dhgen_model dhgen_abi PkgConfig::GINAC fmt::fmt
                                             nlohmann_json::nlohmann_json)  # generation_json.hpp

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
configure_file(${PROJECT_SOURCE_DIR}/runtime/kernels/bundled_registry.cpp.in
               ${PROJECT_BINARY_DIR}/bundled_registry.cpp @ONLY)
add_library(dhgen_generated STATIC ${GENERATED_SOURCES} ${PROJECT_BINARY_DIR}/bundled_registry.cpp)
target_include_directories(dhgen_generated PUBLIC ${PROJECT_SOURCE_DIR}/generated
                                           ${PROJECT_SOURCE_DIR}/runtime)
target_link_libraries(dhgen_generated PUBLIC dhgen_abi Eigen3::Eigen)

# The runtime: the kernel interface and its backends (kernels/), kernels compiled on demand
# (jit/), the operating system's services (system/), analyses (analysis/), writers (output/).
file(GLOB_RECURSE RUNTIME_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/runtime/*.cpp)
add_library(dhgen_runtime STATIC ${RUNTIME_SOURCES})
target_include_directories(dhgen_runtime PUBLIC ${PROJECT_SOURCE_DIR}/runtime
                                         ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(dhgen_runtime PRIVATE DHGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(dhgen_runtime PUBLIC dhgen_model dhgen_abi dhgen_generated ${orocos_kdl_LIBRARIES}
                                    ${CMAKE_DL_LIBS} fmt::fmt nlohmann_json::nlohmann_json
                                    PRIVATE dhgen_generator OpenMP::OpenMP_CXX yaml-cpp
                                            PkgConfig::NLOPT)

# The thesis's case studies and their report (apps/thesis/): `dhgen thesis` only, not installed.
file(GLOB THESIS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/thesis/*.cpp)
# The report's text (apps/thesis/report.template) embedded as a string; CMake reruns when it changes.
file(READ ${PROJECT_SOURCE_DIR}/apps/thesis/report.template DHGEN_THESIS_REPORT)
configure_file(${PROJECT_SOURCE_DIR}/apps/thesis/report_text.cpp.in
               ${PROJECT_BINARY_DIR}/thesis_report_text.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/apps/thesis/report.template)
add_library(dhgen_thesis STATIC ${THESIS_SOURCES} ${PROJECT_BINARY_DIR}/thesis_report_text.cpp)
target_include_directories(dhgen_thesis PUBLIC ${PROJECT_SOURCE_DIR}/apps)
target_compile_definitions(dhgen_thesis PRIVATE DHGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(dhgen_thesis PUBLIC dhgen_runtime PRIVATE fmt::fmt yaml-cpp OpenMP::OpenMP_CXX)

# The page of `dhgen view` (apps/view/): its HTML and script embedded as strings; CMake reruns
# when they change. Linked by the program and the thesis (whose report links a view).
file(READ ${PROJECT_SOURCE_DIR}/apps/view/view.html DHGEN_VIEW_HTML)
file(READ ${PROJECT_SOURCE_DIR}/apps/view/view.js DHGEN_VIEW_JS)
configure_file(${PROJECT_SOURCE_DIR}/apps/view/view_text.cpp.in ${PROJECT_BINARY_DIR}/view_text.cpp
               @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/apps/view/view.html ${PROJECT_SOURCE_DIR}/apps/view/view.js)
add_library(dhgen_view STATIC ${PROJECT_SOURCE_DIR}/apps/view/view_page.cpp
                              ${PROJECT_BINARY_DIR}/view_text.cpp)
target_include_directories(dhgen_view PUBLIC ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(dhgen_view PUBLIC dhgen_model PRIVATE dhgen_generator
                                        nlohmann_json::nlohmann_json)

# The command-line program.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/*.cpp)
add_executable(dhgen ${APP_SOURCES})
target_compile_options(dhgen PRIVATE ${DHGEN_DRIVER_OPTIONS})
target_compile_definitions(dhgen PRIVATE DHGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(urdfdom REQUIRED)  # dhgen import (apps/urdf_import.cpp)
target_link_libraries(dhgen PRIVATE dhgen_thesis dhgen_view dhgen_runtime dhgen_generator CLI11::CLI11
                                    nlohmann_json::nlohmann_json fmt::fmt urdfdom::urdfdom_model)

# The build regenerates the bundled robots into the build tree; the test
# `generated_up_to_date` fails if they differ from what is committed under generated/.
file(GLOB BUNDLED_MODELS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/robots/*.yaml)
set(REGEN_DIR ${PROJECT_BINARY_DIR}/regenerated)
set(REGEN_OUTPUTS "")
foreach(model ${BUNDLED_MODELS})
  get_filename_component(robot ${model} NAME_WE)
  set(outs ${REGEN_DIR}/${robot}/${robot}.hpp ${REGEN_DIR}/${robot}/${robot}.cpp)
  add_custom_command(OUTPUT ${outs}
    COMMAND ${CMAKE_COMMAND} -E env ${DHGEN_SANITIZER_ENV}
            $<TARGET_FILE:dhgen> generate ${model} -o ${REGEN_DIR} --quiet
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
    target_compile_options(${name} PRIVATE ${DHGEN_DRIVER_OPTIONS})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_compile_definitions(${name} PRIVATE DHGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      DHGEN_BINARY="$<TARGET_FILE:dhgen>" DHGEN_REGEN_DIR="${REGEN_DIR}")
    target_link_libraries(${name} PRIVATE dhgen_runtime dhgen_generator GTest::gtest_main
                                          nlohmann_json::nlohmann_json)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${DHGEN_SANITIZER_ENV}")
  endforeach()
  target_link_libraries(test_thesis PRIVATE dhgen_thesis dhgen_view)
  find_package(ZLIB REQUIRED)  # test_view reads Chromium's PNG screenshots
  target_link_libraries(test_view PRIVATE dhgen_view ZLIB::ZLIB)
  # Every include points one way: apps -> runtime -> {generator/model, templates/abi};
  # generator -> {generator/model, templates/abi} (docs/design.md, Layout).
  add_test(NAME include_direction
    COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
            -P ${PROJECT_SOURCE_DIR}/tests/include_direction.cmake)
  add_test(NAME add_kernels_semicolon
    COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
            -P ${PROJECT_SOURCE_DIR}/tests/add_kernels_semicolon.cmake)
  set_tests_properties(add_kernels_semicolon PROPERTIES
    PASS_REGULAR_EXPRESSION "planar2r.yaml contains ';'")
  # No function over 80 lines, no .cpp over 500 (docs/design.md, Sizes).
  find_program(DHGEN_PYTHON3 python3)
  if(DHGEN_PYTHON3)
    add_test(NAME function_lengths
      COMMAND ${DHGEN_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/function_lengths.py ${PROJECT_SOURCE_DIR})
  endif()
  add_test(NAME suite_names
    COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/tests/suite_names.cmake)
  # The hostile inputs of tests/hostile/ through the fuzz entry point, each in its own
  # process that ctest kills after TIMEOUT: an error naming its line (valid_*.yaml: a valid
  # model), never a hang. With a pass pattern ctest ignores the exit status, so a sanitizer's
  # report (a leak is reported at exit) is matched as a failure.
  add_executable(fuzz_model_replay tests/fuzz/model_fuzzer.cpp tests/fuzz/replay_main.cpp)
  target_link_libraries(fuzz_model_replay PRIVATE dhgen_generator)
  file(GLOB HOSTILE_INPUTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/hostile/*.yaml)
  foreach(input ${HOSTILE_INPUTS})
    get_filename_component(name ${input} NAME_WE)
    set(outcome "located error: fuzz.yaml:[1-9][0-9]*: ")
    if(name MATCHES "^valid_")
      set(outcome "valid model")
    endif()
    add_test(NAME hostile.${name} COMMAND fuzz_model_replay ${input})
    set_tests_properties(hostile.${name} PROPERTIES TIMEOUT 60 ENVIRONMENT "${DHGEN_SANITIZER_ENV}"
      PASS_REGULAR_EXPRESSION "${outcome}" FAIL_REGULAR_EXPRESSION "Sanitizer|runtime error")
  endforeach()
  # Every bundled arm's LaTeX document compiles with pdflatex (skipped without it).
  foreach(model ${BUNDLED_MODELS})
    get_filename_component(robot ${model} NAME_WE)
    add_test(NAME latex_compiles.${robot}
      COMMAND sh ${PROJECT_SOURCE_DIR}/tests/latex_compiles.sh $<TARGET_FILE:dhgen> ${model}
              ${PROJECT_BINARY_DIR}/latex_compiles/${robot})
    set_tests_properties(latex_compiles.${robot} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120
                         ENVIRONMENT "${DHGEN_SANITIZER_ENV}")
  endforeach()
  # The LaTeX of the arm whose simplification depended on GiNaC's term order is the same in
  # every process (tests/latex_deterministic.sh).
  add_test(NAME latex_deterministic.puma3
    COMMAND sh ${PROJECT_SOURCE_DIR}/tests/latex_deterministic.sh $<TARGET_FILE:dhgen>
            ${PROJECT_SOURCE_DIR}/robots/puma3.yaml ${PROJECT_BINARY_DIR}/latex_deterministic 40)
  set_tests_properties(latex_deterministic.puma3 PROPERTIES TIMEOUT 300
                       ENVIRONMENT "${DHGEN_SANITIZER_ENV}")
  # Every generated source compiles without a warning under -Wall -Wextra -Wshadow -Wconversion
  # (docs/design.md, The generated code): the bundled robots' as committed, and one model's as
  # the kernel cache generates it on demand.
  set(DHGEN_WARNING_FLAGS -Wall -Wextra -Wshadow -Wconversion -Werror)
  get_target_property(eigen_dirs Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  set(warning_args -DCOMPILER=${CMAKE_CXX_COMPILER})
  foreach(var FLAGS EIGEN INCLUDES)
    set(list ${DHGEN_WARNING_FLAGS})
    if(var STREQUAL "EIGEN")
      set(list ${eigen_dirs})
    elseif(var STREQUAL "INCLUDES")
      set(list ${PROJECT_SOURCE_DIR}/generated ${PROJECT_SOURCE_DIR}/templates/abi)
    endif()
    string(REPLACE ";" "|" list "${list}")
    list(APPEND warning_args "-D${var}=${list}")
  endforeach()
  foreach(src ${GENERATED_SOURCES})
    get_filename_component(robot ${src} NAME_WE)
    add_test(NAME generated_warnings.${robot}
      COMMAND ${CMAKE_COMMAND} ${warning_args} -DSOURCE=${src}
              -P ${PROJECT_SOURCE_DIR}/tests/generated_warnings.cmake)
  endforeach()
  add_test(NAME generated_warnings.on_demand.iiwa14
    COMMAND ${CMAKE_COMMAND} ${warning_args} -DDHGEN=$<TARGET_FILE:dhgen>
            -DMODEL=${PROJECT_SOURCE_DIR}/tests/models/iiwa14.yaml
            -DOUT_DIR=${PROJECT_BINARY_DIR}/generated_warnings
            -P ${PROJECT_SOURCE_DIR}/tests/generated_warnings.cmake)
  set_tests_properties(generated_warnings.on_demand.iiwa14 PROPERTIES
                       ENVIRONMENT "${DHGEN_SANITIZER_ENV}")
  add_test(NAME generated_up_to_date
    COMMAND ${CMAKE_COMMAND} -DREGEN_DIR=${REGEN_DIR} -DGENERATED_DIR=${PROJECT_SOURCE_DIR}/generated
            -P ${PROJECT_SOURCE_DIR}/tests/compare_generated.cmake)
  # `dhgen generate puma560 --ikfast-api` compiled into a consumer of IKFast's interface, with
  # the minimal ikfast.h of tests/ikfast/ (docs/testing.md).
  set(IKFAST_DIR ${PROJECT_BINARY_DIR}/ikfast/puma560)
  add_custom_command(OUTPUT ${IKFAST_DIR}/puma560_ikfast.cpp ${IKFAST_DIR}/puma560.cpp
    COMMAND ${CMAKE_COMMAND} -E env ${DHGEN_SANITIZER_ENV}
            $<TARGET_FILE:dhgen> generate puma560 --ikfast-api -o ${PROJECT_BINARY_DIR}/ikfast --quiet
    DEPENDS dhgen)
  add_executable(ikfast_consumer tests/ikfast/consumer.cpp ${IKFAST_DIR}/puma560.cpp)
  set_source_files_properties(tests/ikfast/consumer.cpp PROPERTIES
                              OBJECT_DEPENDS ${IKFAST_DIR}/puma560_ikfast.cpp)
  target_include_directories(ikfast_consumer PRIVATE ${PROJECT_SOURCE_DIR}/tests/ikfast ${IKFAST_DIR})
  target_link_libraries(ikfast_consumer PRIVATE Eigen3::Eigen)
  add_test(NAME ikfast_consumer COMMAND ikfast_consumer)
endif()

if(DHGEN_BUILD_FUZZERS)
  add_executable(fuzz_model tests/fuzz/model_fuzzer.cpp)
  target_link_libraries(fuzz_model PRIVATE dhgen_generator)
  target_link_options(fuzz_model PRIVATE -fsanitize=fuzzer)
endif()

if(DHGEN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  list(FILTER BENCH_SOURCES EXCLUDE REGEX "/bench_pinocchio\\.cpp$")  # below, when found
  foreach(src ${BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE dhgen_runtime benchmark::benchmark)
  endforeach()
  # bench_sincos's candidates, each with the flags it needs (bench/sincos/candidates.hpp).
  foreach(isa sse avx2)
    add_library(bench_libmvec_${isa} OBJECT bench/sincos/libmvec.cpp)
    target_compile_options(bench_libmvec_${isa} PRIVATE -O3 -ffast-math -fopenmp-simd
                           $<$<STREQUAL:${isa},avx2>:-mavx2>)
    target_compile_definitions(bench_libmvec_${isa} PRIVATE DHGEN_LIBMVEC_NAME=libmvec_${isa}_sincos)
  endforeach()
  add_library(bench_dhgen_avx2 OBJECT bench/sincos/dhgen_avx2.cpp)
  target_include_directories(bench_dhgen_avx2 PRIVATE ${PROJECT_SOURCE_DIR}/templates/abi)
  target_compile_options(bench_dhgen_avx2 PRIVATE -mavx2)
  target_link_libraries(bench_sincos PRIVATE bench_libmvec_sse bench_libmvec_avx2 bench_dhgen_avx2 mvec)
  # The bundled kernels built again, loaded by bench_kernels beside the compiled-in ones:
  # with libm's sin and cos one angle at a time, as before the vectorised sines and cosines
  # (generated-libm), and with -mavx2 (generated-avx2).
  foreach(variant libm avx2)
    add_library(bench_generated_${variant} MODULE ${GENERATED_SOURCES})
    target_include_directories(bench_generated_${variant} PRIVATE ${PROJECT_SOURCE_DIR}/generated
                                                          ${PROJECT_SOURCE_DIR}/templates/abi)
    target_link_libraries(bench_generated_${variant} PRIVATE Eigen3::Eigen)
    target_link_options(bench_generated_${variant} PRIVATE -Wl,-Bsymbolic)
    add_dependencies(bench_kernels bench_generated_${variant})
  endforeach()
  target_compile_definitions(bench_generated_libm PRIVATE DHGEN_SINCOS_LIBM)
  target_compile_options(bench_generated_avx2 PRIVATE -mavx2)
  target_compile_definitions(bench_kernels PRIVATE
    DHGEN_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"  # tests/models/ur5e.yaml
    DHGEN_BENCH_LIBM="$<TARGET_FILE:bench_generated_libm>"
    DHGEN_BENCH_AVX2="$<TARGET_FILE:bench_generated_avx2>")
  # Pinocchio side by side (bench/bench_pinocchio.cpp, docs/benchmarks.md, Pinocchio side by
  # side): built only when a Pinocchio is at hand, its headers at DHGEN_PINOCCHIO_INCLUDE_DIR
  # (used header-only) or an installed CMake package. Debian 12 packages none, and nothing
  # else in dhgen needs it: left empty, this is skipped.
  set(DHGEN_PINOCCHIO_INCLUDE_DIR "" CACHE PATH
      "Folder holding pinocchio/fwd.hpp, to build bench_pinocchio header-only (optional)")
  if(DHGEN_PINOCCHIO_INCLUDE_DIR)
    if(NOT EXISTS "${DHGEN_PINOCCHIO_INCLUDE_DIR}/pinocchio/fwd.hpp")
      message(FATAL_ERROR "DHGEN_PINOCCHIO_INCLUDE_DIR: no pinocchio/fwd.hpp in "
                          "'${DHGEN_PINOCCHIO_INCLUDE_DIR}'")
    endif()
    add_executable(bench_pinocchio bench/bench_pinocchio.cpp)
    target_include_directories(bench_pinocchio SYSTEM PRIVATE "${DHGEN_PINOCCHIO_INCLUDE_DIR}")
    target_link_libraries(bench_pinocchio PRIVATE dhgen_runtime benchmark::benchmark)
  else()
    find_package(pinocchio 3 CONFIG QUIET)  # Convention and crba/aba's convention: 3.x
    if(pinocchio_FOUND)
      add_executable(bench_pinocchio bench/bench_pinocchio.cpp)
      target_link_libraries(bench_pinocchio PRIVATE dhgen_runtime benchmark::benchmark
                                                    pinocchio::pinocchio)
    endif()
  endif()
endif()

# --- Installing, the CMake package, the Debian package, the Python module, URDF tests ---
# `cmake --install build` installs the program, the runtime libraries and headers (under
# include/dhgen), the bundled models (share/dhgen/robots, found by the installed program
# beside itself: runtime/system/data_dir.hpp) and the package dhgenConfig.cmake with
# dhgen_add_kernels (cmake/).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(DHGEN_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/dhgen)
set(DHGEN_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/dhgen)
set(DHGEN_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/dhgen)
target_compile_definitions(dhgen_runtime PRIVATE
  DHGEN_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/dhgen")
target_link_libraries(dhgen_runtime PUBLIC nlohmann_json::nlohmann_json)  # output/json.hpp
# The source-tree include folders serve the build tree only; installed, the headers are in one.
foreach(lib abi model generator generated runtime)
  get_target_property(dirs dhgen_${lib} INTERFACE_INCLUDE_DIRECTORIES)
  set(interface "$<INSTALL_INTERFACE:${DHGEN_INSTALL_INCLUDEDIR}>")
  foreach(dir ${dirs})
    if(dir MATCHES "^${PROJECT_SOURCE_DIR}/")
      list(APPEND interface "$<BUILD_INTERFACE:${dir}>")
    else()
      list(APPEND interface "${dir}")
    endif()
  endforeach()
  set_target_properties(dhgen_${lib} PROPERTIES EXPORT_NAME ${lib}
                                                INTERFACE_INCLUDE_DIRECTORIES "${interface}")
endforeach()
# Two export sets, the package's two components (cmake/dhgenConfig.cmake.in): `kernels`, the
# program alone (an imported executable needs none of the libraries it links), and `runtime`.
install(TARGETS dhgen EXPORT dhgenKernelsTargets)
install(TARGETS dhgen_abi dhgen_model dhgen_generator dhgen_generated dhgen_runtime
        EXPORT dhgenRuntimeTargets)
# One include folder, as the build tree's include folders stack: the runtime's tree as it is
# (kernels.hpp, analysis/, output/, ...), the generator's and the model library's headers and
# the ABI headers at its top.
install(DIRECTORY runtime/ generator/ DESTINATION ${DHGEN_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h" PATTERN "model" EXCLUDE)
install(DIRECTORY generator/model/ templates/abi/ DESTINATION ${DHGEN_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
install(DIRECTORY generated/ DESTINATION ${DHGEN_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY robots/ DESTINATION ${DHGEN_INSTALL_DATADIR}/robots)
install(EXPORT dhgenKernelsTargets NAMESPACE dhgen:: DESTINATION ${DHGEN_INSTALL_CMAKEDIR})
install(EXPORT dhgenRuntimeTargets NAMESPACE dhgen:: DESTINATION ${DHGEN_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/dhgenConfig.cmake.in ${PROJECT_BINARY_DIR}/dhgenConfig.cmake
  INSTALL_DESTINATION ${DHGEN_INSTALL_CMAKEDIR} PATH_VARS DHGEN_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dhgenConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dhgenConfig.cmake ${PROJECT_BINARY_DIR}/dhgenConfigVersion.cmake
              cmake/dhgen_add_kernels.cmake DESTINATION ${DHGEN_INSTALL_CMAKEDIR})

# `cpack -G DEB` in build/: a Debian package of all of the above (prefix /usr).
set(CPACK_PACKAGE_NAME dhgen)
set(CPACK_PACKAGE_CONTACT "dhgen maintainers <dhgen@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "closed-form kinematics and dynamics kernels for serial arms from a DH table")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Kernels of a new model are compiled on demand: a compiler and Eigen are needed at run time.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "g++ | c++-compiler, libeigen3-dev")
# What find_package(dhgen), `import dhgen` (dhgen.plot: matplotlib) and `dhgen view` (three.js)
# need besides.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
    "cmake, pkg-config, libginac-dev, libyaml-cpp-dev, libfmt-dev, liborocos-kdl-dev, libnlopt-cxx-dev, python3-numpy, python3-matplotlib, libjs-three")
include(CPack)

if(DHGEN_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(DHGEN_BUILD_TESTS)
  # A consumer project (tests/consumer/) configured and built against a fresh install prefix.
  add_test(NAME cmake_consumer
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
            -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/tests/consumer
            -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer_test -P ${PROJECT_SOURCE_DIR}/tests/consumer/run.cmake)
  set_tests_properties(cmake_consumer PROPERTIES TIMEOUT 600 ENVIRONMENT "${DHGEN_SANITIZER_ENV}")
  # The .deb declares every shared library that its program and module need.
  add_test(NAME deb_depends
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${PROJECT_BINARY_DIR}/deb_test
            -P ${PROJECT_SOURCE_DIR}/tests/deb_depends.cmake)
  set_tests_properties(deb_depends PROPERTIES TIMEOUT 600)
  if(TARGET test_urdf)
    target_link_libraries(test_urdf PRIVATE urdfdom::urdfdom_model)
  endif()
endif()
