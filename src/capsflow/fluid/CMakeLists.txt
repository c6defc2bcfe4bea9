# capsflow_fluid: the wall-bounded shear-flow solver (depends on core only).
add_library(capsflow_fluid STATIC
  grid.cpp base_flow.cpp mode_solver.cpp flow_rate_control.cpp fft.cpp banded.cpp stokes.cpp poisson.cpp operators.cpp navier_stokes.cpp viscosity.cpp diagnostics.cpp
  pure_fluid.cpp centre_fields.cpp slab.cpp slab_stokes.cpp slab_halo.cpp slab_diagnostics.cpp slab_navier_stokes.cpp slab_exchange.cpp
  slab_poisson.cpp)
target_link_libraries(capsflow_fluid
  PUBLIC capsflow_core OpenMP::OpenMP_CXX
  PRIVATE capsflow_options fmt::fmt PkgConfig::FFTW3)
# Complex products without the C99 NaN/Inf recovery branch (our data is finite), so the per-mode
# loops vectorise.
target_compile_options(capsflow_fluid PRIVATE -fcx-limited-range)
