# tests/examples (label examples): every program of the registry
# examples/gallery.txt runs into a scratch folder and must write each of
# its images, non-empty and at its registered size; every example source
# must be registered (examples/gallery.sh check).  The MRI examples fetch
# their data into that folder as `make run` does (examples/mri/fetch.sh);
# when it cannot be fetched they are skipped with a message.  The folder
# stays in the build tree, so the data is fetched once.
if(NOT VLIB_EXAMPLES)
  message(STATUS "vlib: examples not built: the examples test is left out")
  return()
endif()
add_test(NAME examples_gallery
  COMMAND sh ${PROJECT_SOURCE_DIR}/examples/gallery.sh check ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/out)
set_tests_properties(examples_gallery PROPERTIES LABELS examples TIMEOUT 900 PROCESSORS 2)
