# vlib - volume graphics library.  Builds libvlib (static and shared, only
# the API exported), the vlu utility library inside it, tools, examples,
# tests and benchmarks.  Optional dependencies are detected; a build without
# them works and says what it left out.
cmake_minimum_required(VERSION 3.16)
project(vlib VERSION 0.1.0 LANGUAGES C CXX)

include(GNUInstallDirs)
include(CTest)

option(VLIB_WERROR "Treat warnings as errors" OFF)
option(VLIB_ASAN "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VLIB_TSAN "Build with ThreadSanitizer" OFF)
option(VLIB_EXAMPLES "Build the examples" ON)
option(VLIB_TOOLS "Build the tools" ON)
option(VLIB_BENCH "Build the benchmarks" ON)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
# -O3 where the build is optimised, for everything alike (the benchmarks'
# plain loop too): the renderer's small fixed loops are then unrolled
# (DVR 512^2 6% and MIP 8% faster than at -O2, the same bytes: no option
# here lets floating point change).  Tried, no faster: link-time
# optimisation, and the whole library for x86-64-v3.
add_compile_options($<$<CONFIG:RelWithDebInfo,Release>:-O3>)
# no multiply and add fused into one rounding, whatever the target (gcc's
# ISO C mode already says so; clang's default would fuse where -march
# gives FMA): the fast path's AVX2 shading gives the scalar loops' bits,
# and the evaluator's diagonal products the full ones' (eval.c), only so
add_compile_options(-ffp-contract=off)

set(VLIB_WARNINGS -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes)
if(VLIB_WERROR)
  list(APPEND VLIB_WARNINGS -Werror)
endif()
if(VLIB_ASAN)
  # float-cast-overflow: gcc leaves it out of "undefined" (clang, in the fuzz
  # build, has it): a NaN or huge value cast to int is a bug here too
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(VLIB_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# ---- optional dependencies --------------------------------------------------
find_package(PkgConfig)
set(VLIB_HAVE_STB OFF)
if(PkgConfig_FOUND)
  pkg_check_modules(STB IMPORTED_TARGET stb)
  if(STB_FOUND)
    set(VLIB_HAVE_STB ON)
  endif()
endif()
if(NOT VLIB_HAVE_STB)
  message(STATUS "vlib: stb not found (libstb-dev): images other than PPM/PGM are left out")
endif()

# ==== fuzzing (fuzz/) ==================================== begin of block ====
# VLIB_FUZZ=ON (clang only) instruments everything built here for libFuzzer
# (coverage) with AddressSanitizer and UndefinedBehaviorSanitizer, and
# adds the fuzz targets, their seed corpora and their ctest runs (label
# fuzz).  Shared libraries link the sanitizer runtime dynamically: clang
# leaves it out of them, and vlib_shared is linked with --no-undefined.
option(VLIB_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
if(VLIB_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VLIB_FUZZ needs clang: -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined
                   $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,SHARED_LIBRARY>:-shared-libasan>)
endif()
# stb compiled in (fuzz/stb.c), instrumented like the rest, for the fuzz
# targets and the fuzz regression test (tests/fault), when the library has
# stb (VFZ_STB: its objects, else empty); built only for them
set(VFZ_STB "")
if(VLIB_HAVE_STB)
  add_library(vfz_stb OBJECT EXCLUDE_FROM_ALL fuzz/stb.c)
  # stb_image_write shifts signed ints left past their range (a JPEG's
  # bit buffer): undefined, harmless with gcc and clang; not what we hunt
  target_compile_options(vfz_stb PRIVATE -w -fno-sanitize=shift-base)
  target_link_libraries(vfz_stb PRIVATE PkgConfig::STB)
  set(VFZ_STB $<TARGET_OBJECTS:vfz_stb>)
endif()
if(VLIB_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
# ==== fuzzing (fuzz/) ====================================== end of block ====

find_package(Threads REQUIRED)
find_library(M_LIB m)

# ==== volume formats (src/io) ========================== begin of block ====
# NIfTI, NRRD and compressed MetaImage.  Found by hand, not through NIFTIConfig.cmake or
# TeemConfig.cmake: Debian's copies name files that are not installed.  The
# definitions are directory-wide so that tests and tools see what was built
# in; the libraries go into VLIB_LINK by full path, so the exported targets
# and vlib.pc need nothing more from a consumer.
set(VLIB_OPTIONAL_LINK "")
set(VLIB_OPTIONAL_PC "")
find_package(ZLIB)
set(VLIB_HAVE_ZLIB ${ZLIB_FOUND})
if(VLIB_HAVE_ZLIB)
  add_compile_definitions(VLIB_HAVE_ZLIB=1)
  include_directories(SYSTEM ${ZLIB_INCLUDE_DIRS})
else()
  message(STATUS "vlib: zlib not found (zlib1g-dev): compressed MetaImage and .nii.gz are left out")
endif()
find_path(NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti)
find_library(NIFTI2_LIB nifti2)
find_library(ZNZ_LIB znz)
if(NIFTI_INCLUDE_DIR AND NIFTI2_LIB AND ZNZ_LIB AND VLIB_HAVE_ZLIB)
  set(VLIB_HAVE_NIFTI ON)
  # znzlib.h declares its gzip members only with HAVE_ZLIB, as the library was built
  add_compile_definitions(VLIB_HAVE_NIFTI=1 HAVE_ZLIB=1)
  include_directories(SYSTEM ${NIFTI_INCLUDE_DIR})
  list(APPEND VLIB_OPTIONAL_LINK ${NIFTI2_LIB} ${ZNZ_LIB})
  string(APPEND VLIB_OPTIONAL_PC " -lnifti2 -lznz")
else()
  set(VLIB_HAVE_NIFTI OFF)
  message(STATUS "vlib: nifticlib not found (libnifti2-dev, zlib1g-dev): NIfTI volumes are left out")
endif()
find_path(TEEM_INCLUDE_DIR teem/nrrd.h)
find_library(TEEM_LIB teem PATH_SUFFIXES Teem-1.12.0)
if(TEEM_INCLUDE_DIR AND TEEM_LIB)
  set(VLIB_HAVE_TEEM ON)
  add_compile_definitions(VLIB_HAVE_TEEM=1)
  include_directories(SYSTEM ${TEEM_INCLUDE_DIR})
  list(APPEND VLIB_OPTIONAL_LINK ${TEEM_LIB})
  string(APPEND VLIB_OPTIONAL_PC " -lteem")
else()
  set(VLIB_HAVE_TEEM OFF)
  message(STATUS "vlib: teem not found (libteem-dev): NRRD volumes are left out")
endif()
if(VLIB_HAVE_ZLIB)
  list(APPEND VLIB_OPTIONAL_LINK ${ZLIB_LIBRARIES})
  string(APPEND VLIB_OPTIONAL_PC " -lz")
endif()
# ==== volume formats (src/io) ============================ end of block ====

find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  set(VLIB_HAVE_MPI ON)
else()
  set(VLIB_HAVE_MPI OFF)
  message(STATUS "vlib: MPI not found (libopenmpi-dev): vlParallel reports ERR_PVM, rendering stays local")
endif()

# ---- the library -------------------------------------------------------------
file(GLOB_RECURSE VLIB_SOURCES CONFIGURE_DEPENDS src/*.c vlu/*.c)
add_library(vlib_objects OBJECT ${VLIB_SOURCES})
target_compile_options(vlib_objects PRIVATE ${VLIB_WARNINGS})
set_target_properties(vlib_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
  C_VISIBILITY_PRESET hidden)
target_include_directories(vlib_objects PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(vlib_objects PRIVATE _POSIX_C_SOURCE=200809L)
if(VLIB_HAVE_STB)
  target_compile_definitions(vlib_objects PRIVATE VLIB_HAVE_STB=1)
  target_include_directories(vlib_objects PRIVATE ${STB_INCLUDE_DIRS})
endif()

if(VLIB_HAVE_MPI)
  target_compile_definitions(vlib_objects PRIVATE VLIB_HAVE_MPI=1)
  target_include_directories(vlib_objects PRIVATE ${MPI_C_INCLUDE_DIRS})
endif()

set(VLIB_LINK Threads::Threads ${VLIB_OPTIONAL_LINK})
if(M_LIB)
  list(APPEND VLIB_LINK ${M_LIB})
endif()
if(VLIB_HAVE_STB)
  list(APPEND VLIB_LINK PkgConfig::STB)
endif()
if(VLIB_HAVE_MPI)
  list(APPEND VLIB_LINK MPI::MPI_C)
endif()

add_library(vlib_static STATIC $<TARGET_OBJECTS:vlib_objects>)
add_library(vlib_shared SHARED $<TARGET_OBJECTS:vlib_objects>)
foreach(t vlib_static vlib_shared)
  set_target_properties(${t} PROPERTIES OUTPUT_NAME vlib)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PRIVATE ${VLIB_LINK})
endforeach()
target_link_libraries(vlib_static INTERFACE ${VLIB_LINK})
# every symbol the library uses must be defined in it; never unloaded, as
# the threads of its pool (util/threads.c) outlive a render
target_link_options(vlib_shared PRIVATE -Wl,--no-undefined -Wl,-z,nodelete)
set_target_properties(vlib_shared PROPERTIES VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
# internal tests link the static library and reach the module headers
add_library(vlib_internal INTERFACE)
target_link_libraries(vlib_internal INTERFACE vlib_static)
target_include_directories(vlib_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)

# ---- install -----------------------------------------------------------------
install(FILES include/vlib.h include/vlu.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS vlib_static vlib_shared EXPORT vlibTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT vlibTargets NAMESPACE vlib:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vlib)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/vlibConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/vlibConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vlib)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vlibConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vlibConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/vlibConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vlib)
set(VLIB_PC_PRIVATE "-lpthread -lm${VLIB_OPTIONAL_PC}")
set(VLIB_PC_REQUIRES_PRIVATE "")
if(VLIB_HAVE_STB)
  set(VLIB_PC_REQUIRES_PRIVATE "stb")
endif()
if(VLIB_HAVE_MPI)
  string(APPEND VLIB_PC_REQUIRES_PRIVATE " ompi-c")
endif()
configure_file(cmake/vlib.pc.in ${CMAKE_CURRENT_BINARY_DIR}/vlib.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vlib.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---- programs ------------------------------------------------------------------
# Each program is one .c file; examples are examples/<group>/<group>_<name>.c.
function(vlib_program dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${dir}/*.c)
  foreach(src ${srcs})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE ${VLIB_WARNINGS})
    target_link_libraries(${name} PRIVATE vlib_internal)
  endforeach()
endfunction()
if(VLIB_TOOLS)
  vlib_program(tools)
endif()
if(VLIB_EXAMPLES)
  vlib_program(examples)
endif()
if(VLIB_BENCH)
  vlib_program(bench)
endif()

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
