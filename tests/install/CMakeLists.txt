# tests/install: `cmake --install` of this build into a scratch prefix, then
# an out-of-tree program built against it with pkg-config and with
# find_package(vlib), and run (run_install.cmake).
find_program(PKG_CONFIG_EXECUTABLE_FOR_TEST NAMES pkg-config pkgconf)
if(NOT PKG_CONFIG_EXECUTABLE_FOR_TEST)
  message(WARNING "vlib: pkg-config not found: the install test is left out")
  return()
endif()
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
          -DCC=${CMAKE_C_COMPILER} -DCONFIG=$<CONFIG>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 120)
