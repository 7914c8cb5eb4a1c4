# A generated source compiles without a warning under the flags robot controllers often build
# with (docs/design.md, The generated code): COMPILER -std=c++17 -fsyntax-only FLAGS, Eigen's
# headers as system headers (their warnings are Eigen's), the include folders the build
# compiles generated sources with. SOURCE is a committed source (generated/<robot>/<robot>.cpp);
# or MODEL is generated first with DHGEN into OUT_DIR, as the kernel cache generates a model it
# compiles on demand. Lists (FLAGS, EIGEN, INCLUDES) are separated by "|".
foreach(var COMPILER FLAGS EIGEN INCLUDES)
  string(REPLACE "|" ";" ${var} "${${var}}")
endforeach()
if(MODEL)
  get_filename_component(robot ${MODEL} NAME_WE)
  file(REMOVE_RECURSE ${OUT_DIR})
  execute_process(COMMAND ${DHGEN} generate ${MODEL} -o ${OUT_DIR} --quiet RESULT_VARIABLE failed)
  if(failed)
    message(FATAL_ERROR "dhgen generate ${MODEL} failed")
  endif()
  set(SOURCE ${OUT_DIR}/${robot}/${robot}.cpp)
  list(APPEND INCLUDES ${OUT_DIR})
endif()
set(args -std=c++17 -fsyntax-only ${FLAGS})
foreach(dir ${EIGEN})
  list(APPEND args -isystem ${dir})
endforeach()
foreach(dir ${INCLUDES})
  list(APPEND args -I${dir})
endforeach()
execute_process(COMMAND ${COMPILER} ${args} ${SOURCE} RESULT_VARIABLE failed
                OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(failed OR NOT out STREQUAL "")
  string(REPLACE ";" " " shown "${COMPILER} ${args} ${SOURCE}")
  message(FATAL_ERROR "${shown}:\n${out}")
endif()
message(STATUS "no warning: ${SOURCE}")
