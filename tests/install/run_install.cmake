# run_install.cmake - install the build into a fresh prefix, then build the
# out-of-tree consumer program against it twice -- with pkg-config, and as a
# CMake project using find_package(vlib) -- and run each build.  Fails on
# the first step that does not work.
#   cmake -DBUILD_DIR=<vlib build> -DSOURCE_DIR=<tests/install> -DWORK=<scratch>
#         -DLIBDIR=<lib> -DCC=<C compiler> [-DCONFIG=<config>] -P run_install.cmake
cmake_minimum_required(VERSION 3.16)
foreach(v BUILD_DIR SOURCE_DIR WORK LIBDIR CC)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_install: -D${v}=... is missing")
  endif()
endforeach()

function(run what)
  cmake_parse_arguments(R "" "DIR" "COMMAND;ENV" ${ARGN})
  if(NOT R_DIR)
    set(R_DIR "${WORK}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env ${R_ENV} ${R_COMMAND}
    WORKING_DIRECTORY "${R_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${R_COMMAND}")
    message(FATAL_ERROR "install test: ${what} failed (${rc})\n  ${cmd}\n${out}\n${err}")
  endif()
  set(RUN_OUT "${out}" PARENT_SCOPE)
endfunction()

set(prefix "${WORK}/prefix")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(config_args "")
if(CONFIG)
  set(config_args --config "${CONFIG}")
endif()

# 1. install
run("cmake --install" COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}" ${config_args})
foreach(f include/vlib.h include/vlu.h ${LIBDIR}/libvlib.a ${LIBDIR}/libvlib.so
    ${LIBDIR}/pkgconfig/vlib.pc ${LIBDIR}/cmake/vlib/vlibConfig.cmake
    ${LIBDIR}/cmake/vlib/vlibConfigVersion.cmake ${LIBDIR}/cmake/vlib/vlibTargets.cmake)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "install test: ${f} was not installed")
  endif()
endforeach()
set(libpath "${prefix}/${LIBDIR}")
set(runenv "LD_LIBRARY_PATH=${libpath}")

# 2. pkg-config: the flags must point into the prefix, not where the build
#    was configured to install
set(pcenv "PKG_CONFIG_PATH=${libpath}/pkgconfig")
run("pkg-config --cflags --libs vlib" ENV ${pcenv} COMMAND pkg-config --cflags --libs vlib)
string(STRIP "${RUN_OUT}" pcflags)
message(STATUS "pkg-config --cflags --libs vlib: ${pcflags}")
separate_arguments(pcflags UNIX_COMMAND "${pcflags}")
set(found_I OFF)
set(found_L OFF)
get_filename_component(want_I "${prefix}/include" REALPATH)
get_filename_component(want_L "${libpath}" REALPATH)
foreach(f ${pcflags})
  if(f MATCHES "^-I(.*)")
    get_filename_component(d "${CMAKE_MATCH_1}" REALPATH)
    if(d STREQUAL want_I)
      set(found_I ON)
    endif()
  elseif(f MATCHES "^-L(.*)")
    get_filename_component(d "${CMAKE_MATCH_1}" REALPATH)
    if(d STREQUAL want_L)
      set(found_L ON)
    elseif(EXISTS "${d}/libvlib.so" OR EXISTS "${d}/libvlib.a")
      message(FATAL_ERROR "install test: pkg-config names another vlib: -L${d}")
    endif()
  endif()
endforeach()
if(NOT found_I OR NOT found_L OR NOT "-lvlib" IN_LIST pcflags)
  message(FATAL_ERROR "install test: pkg-config --cflags --libs vlib must name -I${prefix}/include, "
    "-L${libpath} and -lvlib (the prefix installed into, not the one configured)")
endif()
run("building the consumer with pkg-config"
  COMMAND "${CC}" -std=c11 -Wall -Wextra -Werror "${SOURCE_DIR}/consumer/consumer.c" ${pcflags}
          -o "${WORK}/consumer_pc")
run("the consumer built with pkg-config" ENV ${runenv} COMMAND "${WORK}/consumer_pc")
message(STATUS "pkg-config build: ${RUN_OUT}")

# 3. find_package(vlib): vlib::vlib (shared) and vlib::vlib_static
run("configuring the CMake consumer"
  COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/consumer" -B "${WORK}/cmake-build"
          "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_C_COMPILER=${CC}" -DCMAKE_BUILD_TYPE=Release
          "-DCMAKE_C_FLAGS=-Wall -Wextra -Werror")
run("building the CMake consumer" COMMAND ${CMAKE_COMMAND} --build "${WORK}/cmake-build" --parallel 2)
foreach(exe consumer consumer_static)
  run("the CMake consumer ${exe}" ENV ${runenv} COMMAND "${WORK}/cmake-build/${exe}")
  message(STATUS "find_package build, ${exe}: ${RUN_OUT}")
endforeach()
