# fuzz/ - libFuzzer targets (VLIB_FUZZ=ON, clang; see the fuzzing block of
# the root CMakeLists.txt, which instruments the whole build):
#   fuzz_load_vlb    vli_load with VLB seeds        (driver vfz_load)
#   fuzz_load_image  vli_load with PNM/PNG/... seeds (driver vfz_load)
#   fuzz_load_nrrd, fuzz_load_meta, fuzz_load_nifti, fuzz_load_den,
#   fuzz_load_df3    vli_load with that reader's seeds (driver vfz_load)
#   fuzz_api         programs through the public API (driver vfz_api)
# The seed corpora are made by fuzz_seeds when the build runs (seeds/).
# ctest runs each target for a few seconds (label fuzz, fuzz/run.sh);
# `make fuzz` runs them for FUZZ_SECONDS each.
add_library(vfz_common STATIC common.c load.c api.c seeds.c)
target_compile_options(vfz_common PRIVATE ${VLIB_WARNINGS})
# keep valid but slow arguments small (fuzz/api.c, "costs")
target_compile_definitions(vfz_common PRIVATE _POSIX_C_SOURCE=200809L VFZ_CHEAP=1)
target_link_libraries(vfz_common PUBLIC vlib_internal)
# tests/place.h: the block-stack probe, shared with the fault tests
target_include_directories(vfz_common PRIVATE ${PROJECT_SOURCE_DIR}/tests)

add_executable(fuzz_seeds seedgen.c)
target_compile_options(fuzz_seeds PRIVATE ${VLIB_WARNINGS})
target_link_libraries(fuzz_seeds PRIVATE vfz_common)
set(VFZ_SEEDS ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/seeds.stamp
  COMMAND fuzz_seeds ${VFZ_SEEDS}
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/seeds.stamp
  DEPENDS fuzz_seeds
  COMMENT "Writing the fuzz seed corpora")
add_custom_target(fuzz_seed_corpus ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/seeds.stamp)

function(vfz_target name driver family dict)
  add_executable(fuzz_${name} target.c ${VFZ_STB})
  target_compile_definitions(fuzz_${name} PRIVATE VFZ_DRIVER=${driver})
  target_compile_options(fuzz_${name} PRIVATE ${VLIB_WARNINGS} -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE vfz_common)
  add_dependencies(fuzz_${name} fuzz_seed_corpus)
  add_test(NAME fuzz_${name}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:fuzz_${name}> ${name}
            ${dict} ${VFZ_SEEDS}/${family} ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz)
endfunction()

vfz_target(load_vlb vfz_load vlb ${CMAKE_CURRENT_SOURCE_DIR}/vlb.dict)
vfz_target(load_image vfz_load image ${CMAKE_CURRENT_SOURCE_DIR}/image.dict)
foreach(reader nrrd meta nifti den df3)
  vfz_target(load_${reader} vfz_load ${reader} ${CMAKE_CURRENT_SOURCE_DIR}/volume.dict)
endforeach()
vfz_target(api vfz_api api none)
