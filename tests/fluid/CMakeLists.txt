# Tests of the fluid solver (src/capsflow/fluid), one executable per source file with logic.
capsflow_test(test_fluid_banded LABEL unit SOURCES banded_test.cpp LIBS capsflow_fluid Eigen3::Eigen)
capsflow_test(test_fluid_stokes LABEL unit SOURCES stokes_test.cpp LIBS capsflow_fluid Eigen3::Eigen)
capsflow_test(test_fluid_navier_stokes LABEL unit SOURCES navier_stokes_test.cpp LIBS capsflow_fluid)
capsflow_test(test_fluid_viscosity LABEL unit SOURCES viscosity_test.cpp LIBS capsflow_fluid)
capsflow_test(test_fluid_diagnostics LABEL unit SOURCES diagnostics_test.cpp LIBS capsflow_fluid)
capsflow_test(test_fluid_grid LABEL unit SOURCES grid_test.cpp LIBS capsflow_fluid)
capsflow_test(test_fluid_fft LABEL unit SOURCES fft_test.cpp LIBS capsflow_fluid)
capsflow_test(test_fluid_operators LABEL unit SOURCES operators_test.cpp LIBS capsflow_fluid)
capsflow_test(test_fluid_pure_fluid LABEL unit SOURCES pure_fluid_test.cpp LIBS capsflow_fluid)
capsflow_test(test_fluid_centre_fields LABEL unit SOURCES centre_fields_test.cpp LIBS capsflow_fluid)
capsflow_test(test_fluid_base_flow LABEL unit SOURCES base_flow_test.cpp LIBS capsflow_fluid)

# The MPI slab solver, run as `mpirun -np P` for P = 1..4 (2 cores here: --oversubscribe, one
# thread per rank). As root, OpenMPI must be told that is allowed; in containers the shared-memory
# transport's single-copy mechanism may be unavailable.
add_executable(test_fluid_slab_stokes slab_stokes_test.cpp ${PROJECT_SOURCE_DIR}/tests/mpi_main.cpp)
target_link_libraries(test_fluid_slab_stokes PRIVATE capsflow_fluid capsflow_options GTest::gtest)
foreach(ranks 1 2 3 4)
  add_test(NAME fluid.slab_stokes.ranks_${ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe $<TARGET_FILE:test_fluid_slab_stokes>)
  set_tests_properties(fluid.slab_stokes.ranks_${ranks} PROPERTIES LABELS "unit;mpi" PROCESSORS 2 TIMEOUT 300
    ENVIRONMENT "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl_vader_single_copy_mechanism=none;OMPI_MCA_rmaps_base_oversubscribe=1")
endforeach()
