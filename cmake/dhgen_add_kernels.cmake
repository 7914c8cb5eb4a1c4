# dhgen_add_kernels(<target> MODEL <file.yaml> [NAME <robot>])
#
# Adds a static library <target> holding the kernels `dhgen generate` emits for the model file
# (relative paths are from the current source directory). They are generated at build time
# into <build>/<target>_dhgen/<robot>/ and again whenever the model file changes; include
# them as "<robot>/<robot>.hpp" (namespace dhgen::generated::<robot>). They need only Eigen.
# <robot> is the model's `name:`, read from the file (NAME overrides that). A model path with
# ';' in it is refused (CMake would split it).
function(dhgen_add_kernels target)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "MODEL;NAME" "")
  if(NOT ARG_MODEL)
    message(FATAL_ERROR "dhgen_add_kernels(${target}): MODEL <file.yaml> is required")
  endif()
  get_filename_component(model "${ARG_MODEL}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  # CMake reads ';' as a list separator (DEPENDS, COMMAND), so such a path would reach dhgen
  # as two arguments: refused here, by name.
  string(FIND "${model}" ";" semicolon)
  if(NOT semicolon EQUAL -1)
    message(FATAL_ERROR "dhgen_add_kernels(${target}): the model path ${model} contains ';', "
                        "which CMake reads as a list separator; rename the file or its folder")
  endif()
  if(NOT EXISTS "${model}")
    message(FATAL_ERROR "dhgen_add_kernels(${target}): no model file ${model}")
  endif()
  set(robot "${ARG_NAME}")
  if(NOT robot)
    # The output files are named after the model's name: configure again when the file changes.
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${model}")
    file(STRINGS "${model}" name_line REGEX "^name:[ \t]*[A-Za-z_][A-Za-z0-9_]*" LIMIT_COUNT 1)
    string(REGEX REPLACE "^name:[ \t]*([A-Za-z_][A-Za-z0-9_]*).*" "\\1" robot "${name_line}")
  endif()
  if(NOT robot)
    message(FATAL_ERROR "dhgen_add_kernels(${target}): ${model} has no line `name: <robot>` "
                        "at its top level; pass NAME <robot>")
  endif()
  set(dir "${CMAKE_CURRENT_BINARY_DIR}/${target}_dhgen")
  set(outputs "${dir}/${robot}/${robot}.hpp" "${dir}/${robot}/${robot}.cpp")
  add_custom_command(OUTPUT ${outputs}
    COMMAND dhgen::dhgen generate "${model}" -o "${dir}" --quiet
    DEPENDS "${model}" "$<TARGET_FILE:dhgen::dhgen>"
    COMMENT "dhgen: generating the kernels of ${robot} from ${ARG_MODEL}"
    VERBATIM)
  add_library(${target} STATIC ${outputs})
  target_include_directories(${target} PUBLIC "${dir}")
  target_link_libraries(${target} PUBLIC Eigen3::Eigen)
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
