# ctest deb_depends: the Debian package (`cpack -G DEB`) declares every shared library its
# programs and modules need (#23 §4). Builds the package from BUILD_DIR into WORK_DIR, reads its
# Depends, and for each library an ELF file of the package names (NEEDED) finds the Debian
# package that holds it (dpkg -S) and requires that package in Depends. Run as
# cmake -DBUILD_DIR=... -DWORK_DIR=... -P.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

include(${CMAKE_CURRENT_LIST_DIR}/run_checked.cmake)

# `text` as a regular expression that matches it literally (package and library names hold
# '+' and '.').
function(escape_regex var text)
  string(REGEX REPLACE "([+.])" "\\\\\\1" escaped "${text}")
  set(${var} "${escaped}" PARENT_SCOPE)
endfunction()

# Whether Depends (`depends` in the caller) names the package `name`, alone or among alternatives.
function(require_declared name why)
  escape_regex(pattern "${name}")
  if(NOT depends MATCHES "(^|[ ,|])${pattern}([ ,(|]|$)")
    message(FATAL_ERROR "Depends lacks ${name}${why}: ${depends}")
  endif()
endfunction()

run(cpack -G DEB --config ${BUILD_DIR}/CPackConfig.cmake -B ${WORK_DIR})
file(GLOB deb ${WORK_DIR}/*.deb)
list(LENGTH deb count)
if(NOT count EQUAL 1)
  message(FATAL_ERROR "expected one .deb in ${WORK_DIR}, got: ${deb}")
endif()
run(dpkg-deb -f ${deb} Depends)
string(STRIP "${out}" depends)
message(STATUS "Depends: ${depends}")
foreach(declared "g++" "libeigen3-dev")
  require_declared(${declared} "")
endforeach()

run(dpkg-deb -x ${deb} ${WORK_DIR}/root)
file(GLOB_RECURSE elves ${WORK_DIR}/root/usr/bin/* ${WORK_DIR}/root/usr/lib/*.so)
if(NOT elves)
  message(FATAL_ERROR "the package holds no program or module")
endif()
set(checked 0)
foreach(elf ${elves})
  run(objdump -p ${elf})
  string(REGEX MATCHALL "NEEDED +[^\n]+" needed "${out}")
  run(ldd ${elf})
  set(resolved "${out}")
  foreach(line ${needed})
    string(REGEX REPLACE "NEEDED +" "" library "${line}")
    escape_regex(pattern "${library}")
    # "libm.so.6 => /lib/x86_64-linux-gnu/libm.so.6 (0x...)", "/lib64/ld-linux-x86-64.so.2 (0x...)"
    string(REGEX MATCH "(/[^ \t\n]*/${pattern}) \\(" found "${resolved}")
    if(NOT found)
      message(FATAL_ERROR "${elf} needs ${library}, which ldd does not find")
    endif()
    set(path ${CMAKE_MATCH_1})
    # usrmerge: a library may be registered under /usr/lib or /lib, by its link or its file.
    file(REAL_PATH ${path} real)
    string(REGEX REPLACE "^/lib/" "/usr/lib/" usr_path "${path}")
    set(rc 1)
    foreach(candidate ${path} ${usr_path} ${real})
      if(NOT rc EQUAL 0)
        execute_process(COMMAND dpkg -S ${candidate} RESULT_VARIABLE rc OUTPUT_VARIABLE owner
                        ERROR_QUIET)
      endif()
    endforeach()
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${elf} needs ${library} (${path}), which no Debian package holds")
    endif()
    string(REGEX REPLACE "[:,].*" "" package "${owner}")
    string(STRIP "${package}" package)
    require_declared(${package} ", which holds ${library} that ${elf} needs")
    math(EXPR checked "${checked} + 1")
  endforeach()
endforeach()
message(STATUS "${checked} needed libraries, each of a package in Depends")
file(REMOVE_RECURSE ${WORK_DIR})
