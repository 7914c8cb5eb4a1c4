# Fails if a file includes across the layers the wrong way (docs/design.md, Layout):
#   apps -> runtime -> {generator/model, templates/abi};  generator -> {generator/model, templates/abi}
# - generator/ (outside generator/model/) includes nothing of runtime/ or apps/;
# - generator/model/ includes only itself and the ABI headers (templates/abi/);
# - runtime/ includes nothing of apps/, nor of generator/ outside generator/model/;
# - templates/abi/ includes nothing of the project (generated code is made of it alone).
# An include is resolved as the compiler does, but against the folders the file's layer may
# see: its own folder, then the layer's include folders; one found only elsewhere in the tree
# (another layer's include folder, or a relative path out of the layer) is reported.
# Usage: cmake -DROOT=<source dir> -P tests/include_direction.cmake
if(NOT ROOT)
  message(FATAL_ERROR "usage: cmake -DROOT=<source dir> -P include_direction.cmake")
endif()

# Every folder an include of the project can resolve in (the targets' include folders), most
# specific first: a file belongs to the first that holds it (generator/model/ before generator/).
set(folders templates/abi generator/model generator runtime apps generated tests bench python)
# The layers checked, with the folders each may include from.
set(layers templates/abi generator/model generator runtime)
set(allowed_templates/abi "")
set(allowed_generator/model generator/model templates/abi)
set(allowed_generator generator generator/model templates/abi)
set(allowed_runtime runtime generator/model templates/abi generated)

# The folder of `folders` that holds the absolute `path`, or "" in `out`.
function(owner_of out path)
  foreach(folder ${folders})
    string(FIND "${path}" "${ROOT}/${folder}/" at)
    if(at EQUAL 0)
      set(${out} ${folder} PARENT_SCOPE)
      return()
    endif()
  endforeach()
  set(${out} "" PARENT_SCOPE)
endfunction()

set(violations 0)
foreach(layer ${layers})
  file(GLOB_RECURSE files "${ROOT}/${layer}/*.h" "${ROOT}/${layer}/*.hpp" "${ROOT}/${layer}/*.cpp"
       "${ROOT}/${layer}/*.in")
  foreach(file ${files})
    owner_of(owner "${file}")
    if(NOT owner STREQUAL layer)
      continue()  # a file of a more specific layer, checked as that layer's
    endif()
    # Resolved as the compiler does: the file's own folder, then its layer's folders, then any.
    get_filename_component(here "${file}" DIRECTORY)
    set(search "${here}")
    foreach(folder ${allowed_${layer}} ${folders})
      list(APPEND search "${ROOT}/${folder}")
    endforeach()
    file(STRINGS "${file}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
    foreach(line ${lines})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*$" "\\1" name "${line}")
      set(target "")
      foreach(dir ${search})
        get_filename_component(path "${name}" ABSOLUTE BASE_DIR "${dir}")
        if(EXISTS "${path}" AND NOT IS_DIRECTORY "${path}")
          set(target "${path}")
          break()
        endif()
      endforeach()
      owner_of(to "${target}")
      if(NOT target OR NOT to)
        continue()  # not a file of the project: a system or a dependency's header
      endif()
      list(FIND allowed_${layer} ${to} index)
      if(index EQUAL -1)
        file(RELATIVE_PATH from_path "${ROOT}" "${file}")
        file(RELATIVE_PATH to_path "${ROOT}" "${target}")
        string(REPLACE ";" ", " may "${allowed_${layer}}")
        if(may)
          set(may "only from ${may}")
        else()
          set(may "nothing of the project")
        endif()
        message(SEND_ERROR "${from_path} includes ${to_path}: ${layer}/ may include ${may} "
                           "(docs/design.md, Layout)")
        math(EXPR violations "${violations} + 1")
      endif()
    endforeach()
  endforeach()
endforeach()
if(violations GREATER 0)
  message(FATAL_ERROR "${violations} include(s) against the direction of the layers")
endif()
message(STATUS "includes point one way: apps -> runtime -> {generator/model, templates/abi}; "
               "generator -> {generator/model, templates/abi}")
