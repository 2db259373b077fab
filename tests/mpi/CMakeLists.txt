# tests/mpi (label mpi): mpi_scene is the program run as parent and slaves;
# mpi_test runs it with 1, 2 and 3 processes and compares what it wrote.
add_executable(mpi_scene mpi_scene.c)
target_compile_options(mpi_scene PRIVATE ${VLIB_WARNINGS})
target_link_libraries(mpi_scene PRIVATE vlib_internal)

add_executable(mpi_test mpi_test.c)
target_compile_options(mpi_test PRIVATE ${VLIB_WARNINGS})
target_link_libraries(mpi_test PRIVATE vlib_testutil)
target_compile_definitions(mpi_test PRIVATE MPI_SCENE="$<TARGET_FILE:mpi_scene>"
  VLIB_HAVE_MPI_TEST=$<BOOL:${VLIB_HAVE_MPI}>)
add_test(NAME mpi_test COMMAND mpi_test WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(mpi_test PROPERTIES LABELS mpi TIMEOUT 300 RUN_SERIAL TRUE)
