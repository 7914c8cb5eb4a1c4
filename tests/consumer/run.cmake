# ctest cmake_consumer: installs the dhgen build BUILD_DIR into a fresh prefix under WORK_DIR,
# configures and builds the consumer project SOURCE_DIR against it, runs it, changes the model
# file and builds again (the kernels must be regenerated), and runs the installed program on a
# model that only the install prefix holds (it must look beside itself, not in the source tree).
# Between, ../consumer_kernels (generated kernels only) is built with the runtime's
# dependencies disabled.
set(prefix ${WORK_DIR}/prefix)
set(build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})

include(${CMAKE_CURRENT_LIST_DIR}/../run_checked.cmake)

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file bin/dhgen lib/cmake/dhgen/dhgenConfig.cmake lib/cmake/dhgen/dhgenConfigVersion.cmake
             include/dhgen/kernels.hpp share/dhgen/robots/planar2r.yaml)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "the install has no ${file}")
  endif()
endforeach()

# The consumer's own copy of a model with named parameters.
configure_file(${prefix}/share/dhgen/robots/planar2r.yaml ${WORK_DIR}/arm.yaml COPYONLY)
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${build} -DCMAKE_PREFIX_PATH=${prefix}
    -DMODEL=${WORK_DIR}/arm.yaml -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${build})
run(${build}/consumer)
# M22 = m2 l2^2 / 3 for a uniform rod (docs/methods.md §2): 1 kg, 0.25 m.
if(NOT out MATCHES "^M22 0.02083333333333")
  message(FATAL_ERROR "unexpected output of the consumer: ${out}")
endif()

# A project of generated kernels only: the kernels component, without the runtime's
# dependencies (#23 §4).
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/../consumer_kernels -B ${WORK_DIR}/kernels_build
    -DCMAKE_PREFIX_PATH=${prefix} -DMODEL=${WORK_DIR}/arm.yaml -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=TRUE -DCMAKE_DISABLE_FIND_PACKAGE_orocos_kdl=TRUE
    -DCMAKE_DISABLE_FIND_PACKAGE_fmt=TRUE -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=TRUE)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/kernels_build)
run(${WORK_DIR}/kernels_build/kernels_consumer)
if(NOT out MATCHES "^M22 0.02083333333333")
  message(FATAL_ERROR "unexpected output of the kernels-only consumer: ${out}")
endif()

# A heavier second link: only regenerated kernels agree with the file (the program checks).
file(READ ${WORK_DIR}/arm.yaml text)
string(REPLACE "m2: 1.0" "m2: 3.0" text "${text}")
file(WRITE ${WORK_DIR}/arm.yaml "${text}")
run(${CMAKE_COMMAND} --build ${build})
run(${build}/consumer)
if(NOT out MATCHES "^M22 0.0625")
  message(FATAL_ERROR "the kernels were not regenerated after the model changed: ${out}")
endif()

# The installed program finds bundled models in <prefix>/share/dhgen/robots.
file(READ ${prefix}/share/dhgen/robots/planar2r.yaml text)
string(REPLACE "name: planar2r" "name: only_installed" text "${text}")
file(WRITE ${prefix}/share/dhgen/robots/only_installed.yaml "${text}")
run(${prefix}/bin/dhgen eval only_installed --q 0.4,-1.3 --backend numeric --json)
if(NOT out MATCHES "\"robot\": \"only_installed\"")
  message(FATAL_ERROR "the installed dhgen did not find its bundled models: ${out}")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
