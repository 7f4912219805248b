# pcl_gaml_parallel: the processes of one job (MPI when started by mpirun, one process
# otherwise), cost-balanced work splits, byte archives to gather results, job-wide progress.
# MPI is a PRIVATE dependency: no public header includes mpi.h, and a build without MPI
# (libopenmpi-dev absent) gives the same API on one process.
set(_gaml_parallel_private)
if(MPI_C_FOUND)
  set(_gaml_parallel_private MPI::MPI_C)
  message(STATUS "pcl_gaml: MPI found (${MPI_C_VERSION}): mpirun -np N gaml eval|estimate|synth|train "
                 "splits the work over N processes")
else()
  message(STATUS "pcl_gaml: MPI not found (Debian: libopenmpi-dev openmpi-bin; scripts/setup installs them): "
                 "every command runs as a single process")
endif()
gaml_add_library(pcl_gaml_parallel
  SOURCES src/communicator.cpp src/partition.cpp src/job_progress.cpp
  PRIVATE ${_gaml_parallel_private})
if(MPI_C_FOUND)
  target_compile_definitions(pcl_gaml_parallel PRIVATE GAML_WITH_MPI=1)
endif()
