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

capsflow_mpi_test(test_fluid_slab_stokes fluid.slab_stokes SOURCES slab_stokes_test.cpp LIBS capsflow_fluid)
