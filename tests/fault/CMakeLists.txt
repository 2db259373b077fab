# tests/fault: the fuzz regression test runs the fuzz drivers (fuzz/*.c) in
# the ordinary builds (gcc, and ASan + UBSan in make check), without the
# bounds on slow arguments the fuzz targets have (VFZ_CHEAP, fuzz/api.c).
if(TARGET test_fuzz_regress)
  set(VFZ_DIR ${PROJECT_SOURCE_DIR}/fuzz)
  target_sources(test_fuzz_regress PRIVATE ${VFZ_DIR}/common.c ${VFZ_DIR}/load.c ${VFZ_DIR}/api.c
                 ${VFZ_DIR}/seeds.c)
  target_include_directories(test_fuzz_regress PRIVATE ${VFZ_DIR})
  # stb compiled in, so that a sanitizer build sees inside it (VFZ_STB,
  # the root CMakeLists.txt)
  target_sources(test_fuzz_regress PRIVATE ${VFZ_STB})
endif()
