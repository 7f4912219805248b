gaml_add_test(test_parallel SOURCES test_parallel.cpp LIBS pcl_gaml_parallel pcl_gaml_pipeline)

# Two-process tests, where an MPI launcher was found (OpenMPI from Debian: openmpi-bin).
if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
  set(_launch ${MPIEXEC_EXECUTABLE})
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE _mpiexec_version ERROR_QUIET)
  if(_mpiexec_version MATCHES "Open MPI|OpenRTE")
    # Two ranks on any machine (even one core), and as root in CI containers.
    list(APPEND _launch --oversubscribe --allow-run-as-root)
    if(GAML_SANITIZE)
      # The ranks' allocation stacks whole, through OpenMPI's frames (no frame pointers), so
      # that tests/sanitize/lsan.supp can name OpenMPI's own leaks (env.sh's options plus this).
      list(APPEND _launch -x ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:fast_unwind_on_malloc=0)
    endif()
  endif()
  add_executable(test_mpi_collectives test_mpi_collectives.cpp)
  target_link_libraries(test_mpi_collectives PRIVATE pcl_gaml_parallel GTest::gtest)
  target_compile_options(test_mpi_collectives PRIVATE ${GAML_WARNINGS})
  add_test(NAME mpi_collectives COMMAND ${_launch} ${MPIEXEC_NUMPROC_FLAG} 2 $<TARGET_FILE:test_mpi_collectives>)
  set_tests_properties(mpi_collectives PROPERTIES TIMEOUT 120)

  list(JOIN _launch " " _launch_line)
  gaml_add_test(test_mpi_cli SOURCES test_mpi_cli.cpp LIBS)
  target_compile_definitions(test_mpi_cli PRIVATE GAML_BINARY="$<TARGET_FILE:gaml>" GAML_MPIRUN="${_launch_line}")
  add_dependencies(test_mpi_cli gaml)
else()
  message(STATUS "pcl_gaml: no MPI launcher found: the two-process tests are not built")
endif()
