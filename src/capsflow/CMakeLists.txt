# One library per layer; each links only the layers below it (see
# docs/architecture.md), so a wrong-way include fails to link.
add_library(capsflow_core STATIC core/error.cpp core/build_info.cpp core/text.cpp core/mpi_session.cpp core/agreed_errors.cpp)
add_dependencies(capsflow_core capsflow_build_info)
target_include_directories(capsflow_core PUBLIC ${PROJECT_SOURCE_DIR}/src PRIVATE ${CAPSFLOW_GENERATED_DIR})
target_link_libraries(capsflow_core PUBLIC MPI::MPI_CXX PRIVATE capsflow_options)


add_library(capsflow_io STATIC io/json_writer.cpp io/json_reader.cpp io/csv_table.cpp io/run_log.cpp io/run_directory.cpp io/progress.cpp
  io/hdf5_file.cpp io/membrane_series.cpp io/checkpoint.cpp io/field_series.cpp io/write_check.cpp io/appended_file.cpp
  io/run_lock.cpp io/run_contents.cpp io/series_truncation.cpp)
target_link_libraries(capsflow_io PUBLIC capsflow_core PRIVATE capsflow_options fmt::fmt hdf5::hdf5 nlohmann_json::nlohmann_json)

add_library(capsflow_mesh STATIC mesh/tri_mesh.cpp mesh/split.cpp mesh/geodesic.cpp mesh/shapes.cpp mesh/mesh_io.cpp mesh/quality.cpp
  mesh/vertex_measures.cpp)
target_link_libraries(capsflow_mesh PUBLIC capsflow_core PRIVATE capsflow_options fmt::fmt)

# Random packing of capsules (the [suspension] section); below config, which
# expands [suspension] into [[capsule]] tables when it builds a configuration.
add_library(capsflow_packing STATIC packing/bodies.cpp packing/contact.cpp packing/packer.cpp)
target_link_libraries(capsflow_packing PUBLIC capsflow_mesh PRIVATE capsflow_options fmt::fmt)

add_library(capsflow_config STATIC
  config/value.cpp config/schema.cpp config/resolved.cpp config/loader.cpp config/config.cpp config/explain.cpp
  config/suspension.cpp config/start_overlap.cpp)
target_link_libraries(capsflow_config PUBLIC capsflow_core PRIVATE capsflow_packing capsflow_options fmt::fmt tomlplusplus::tomlplusplus)

add_library(capsflow_subdivision STATIC
  subdivision/loop_rules.cpp subdivision/box_spline.cpp subdivision/patch.cpp subdivision/limit_evaluation.cpp
  subdivision/subdivision_matrix.cpp subdivision/quadrature.cpp subdivision/stencils.cpp subdivision/surface_geometry.cpp
  subdivision/refine.cpp)
target_link_libraries(capsflow_subdivision PUBLIC capsflow_mesh Eigen3::Eigen PRIVATE capsflow_options OpenMP::OpenMP_CXX)

add_library(capsflow_membrane STATIC membrane/forces.cpp membrane/tensions.cpp membrane/element_strain.cpp membrane/law_choice.cpp)
target_link_libraries(capsflow_membrane PUBLIC capsflow_subdivision PRIVATE capsflow_options OpenMP::OpenMP_CXX)

add_library(capsflow_ib STATIC ib/transfer.cpp ib/marker_transfer.cpp ib/velocity_correction.cpp)
target_link_libraries(capsflow_ib PUBLIC capsflow_core PRIVATE capsflow_options fmt::fmt OpenMP::OpenMP_CXX)
add_subdirectory(fluid)

add_library(capsflow_analysis STATIC analysis/taylor_deformation.cpp analysis/motion.cpp analysis/trajectory.cpp analysis/diffusion.cpp)
target_link_libraries(capsflow_analysis PUBLIC capsflow_subdivision PRIVATE capsflow_options fmt::fmt)

add_library(capsflow_sim STATIC sim/capsule.cpp sim/face_lattices.cpp sim/indicator.cpp sim/simulation.cpp sim/simulation_state.cpp sim/capsule_rows.cpp
  sim/contact.cpp sim/repulsion.cpp sim/volume_correction.cpp sim/separation.cpp sim/sphere_mobility.cpp
  sim/marker_velocity.cpp sim/slab_coupling.cpp sim/followers.cpp sim/capsule_owners.cpp sim/field_sampling.cpp
  sim/viscosity_contrast.cpp)
target_link_libraries(capsflow_sim PUBLIC capsflow_config capsflow_io capsflow_membrane capsflow_ib capsflow_fluid capsflow_analysis
                      PRIVATE capsflow_options fmt::fmt)

# The run: the time loop with its observers (time series, snapshots, contact checks, watches)
# and checkpoints, above the physics (docs/architecture.md, "The run loop").
add_library(capsflow_driver STATIC driver/run_loop.cpp driver/time_series.cpp driver/snapshots.cpp driver/membrane_output.cpp
  driver/field_output.cpp driver/contact_output.cpp driver/quality_watch.cpp driver/image_watch.cpp)
target_link_libraries(capsflow_driver PUBLIC capsflow_sim capsflow_io PRIVATE capsflow_options fmt::fmt)
