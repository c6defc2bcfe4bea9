# The plotting tools (tools/*.py) on a small real run: a 16^3 grid, a level-2
# capsule, 40 steps with membrane and shear-plane fluid snapshots. Each test
# runs one tool and checks that it wrote a non-empty PNG. Catches: tools that
# break on real output (dataset names, shapes, columns), and `capsflow run`
# no longer drawing RUN/plots/timeseries.png at the end.
set(TOOLS_RUN ${CMAKE_CURRENT_BINARY_DIR}/tiny_run)
set(TOOLS_PY /usr/bin/python3)
# (Removed first rather than replaced with --force: a run left by a capsflow
# before the .capsflow-run marker is not one --force may replace.)
add_test(NAME tools.tiny_run
  COMMAND sh -c "rm -rf \"$1\" && shift && exec \"$@\"" sh ${TOOLS_RUN} $<TARGET_FILE:capsflow> run --out ${TOOLS_RUN} --threads 1
    --set grid.cells=[16,16,16] --set domain.size=[8.0,8.0,8.0] --set capsule[0].level=2
    --set time.dt=0.01 --set time.t_end=0.4 --set output.every=2 --set output.membranes_every=10
    --set output.fields_every=20 --set output.membranes_refine=1 --set checkpoint.minutes=0)
set_tests_properties(tools.tiny_run PROPERTIES FIXTURES_SETUP tools_run LABELS integration)
# The same with volume snapshots of the fluid, 10 steps.
set(TOOLS_VOLUME_RUN ${CMAKE_CURRENT_BINARY_DIR}/tiny_volume_run)
add_test(NAME tools.tiny_volume_run
  COMMAND sh -c "rm -rf \"$1\" && shift && exec \"$@\"" sh ${TOOLS_VOLUME_RUN} $<TARGET_FILE:capsflow> run --out ${TOOLS_VOLUME_RUN}
    --threads 1 --no-plots
    --set grid.cells=[16,16,16] --set domain.size=[8.0,8.0,8.0] --set capsule[0].level=2
    --set time.dt=0.01 --set time.t_end=0.1 --set output.every=2 --set output.membranes_every=5
    --set output.fields_every=5 --set output.fields=\"volume\" --set checkpoint.minutes=0)
set_tests_properties(tools.tiny_volume_run PROPERTIES FIXTURES_SETUP tools_run LABELS integration)

# check_png(<test name> <png> <command...>): runs the command, then checks the PNG's signature and size.
function(check_png name png)
  add_test(NAME ${name}
    COMMAND sh -c "rm -f '${png}' && \"$@\" && test -s '${png}' && head -c 8 '${png}' | grep -q PNG" sh ${ARGN})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED tools_run LABELS integration)
endfunction()

set(T ${PROJECT_SOURCE_DIR}/tools)
set(O ${CMAKE_CURRENT_BINARY_DIR}/png)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/reference.csv "t,D,theta_over_pi\n0.1,0.01,0.25\n0.3,0.03,0.22\n")
add_test(NAME tools.run_draws_timeseries COMMAND sh -c "test -s '${TOOLS_RUN}/plots/timeseries.png'")
set_tests_properties(tools.run_draws_timeseries PROPERTIES FIXTURES_REQUIRED tools_run LABELS integration)
check_png(tools.plot_timeseries ${O}/timeseries.png ${TOOLS_PY} ${T}/plot_timeseries.py ${TOOLS_RUN} ${TOOLS_RUN}/capsules.csv
  --label first --label second --reference ${CMAKE_CURRENT_BINARY_DIR}/reference.csv:literature --out ${O}/timeseries.png)
check_png(tools.plot_capsules ${TOOLS_RUN}/plots/deformation.png ${TOOLS_PY} ${T}/plot_capsules.py ${TOOLS_RUN})
check_png(tools.plot_mesh_health ${O}/mesh_health.png ${TOOLS_PY} ${T}/plot_mesh_health.py ${TOOLS_RUN} ${TOOLS_RUN}
  --label first --label second --out ${O}/mesh_health.png)
check_png(tools.plot_shapes_curvature ${O}/shapes_h.png ${TOOLS_PY} ${T}/plot_shapes.py ${TOOLS_RUN} --out ${O}/shapes_h.png)
check_png(tools.plot_shapes_force ${O}/shapes_f.png ${TOOLS_PY} ${T}/plot_shapes.py ${TOOLS_RUN} --step 20 --color force_magnitude
  --out ${O}/shapes_f.png)
check_png(tools.plot_streamlines ${O}/stream.png ${TOOLS_PY} ${T}/plot_streamlines.py ${TOOLS_RUN} --out ${O}/stream.png)
check_png(tools.plot_streamlines_capsule_frame ${O}/stream_c.png ${TOOLS_PY} ${T}/plot_streamlines.py ${TOOLS_RUN} --step 20
  --frame capsule --out ${O}/stream_c.png)
check_png(tools.plot_shapes_refined ${O}/shapes_r.png ${TOOLS_PY} ${T}/plot_shapes.py ${TOOLS_RUN} --refined --out ${O}/shapes_r.png)
# Fig. 21-style snapshot: capsules wrapped into the box by their centroids, both fields side by side.
check_png(tools.plot_suspension ${O}/suspension.png ${TOOLS_PY} ${T}/plot_suspension.py ${TOOLS_RUN} --out ${O}/suspension.png)
check_png(tools.plot_streamlines_volume ${O}/stream_v.png ${TOOLS_PY} ${T}/plot_streamlines.py ${TOOLS_VOLUME_RUN}
  --out ${O}/stream_v.png)
# The XDMF files parsed as XML with every HDF5 reference and shape checked (tools/check_xdmf.py).
add_test(NAME tools.check_xdmf COMMAND ${TOOLS_PY} ${T}/check_xdmf.py ${TOOLS_RUN})
add_test(NAME tools.check_xdmf_volume COMMAND ${TOOLS_PY} ${T}/check_xdmf.py ${TOOLS_VOLUME_RUN})
set_tests_properties(tools.check_xdmf tools.check_xdmf_volume PROPERTIES FIXTURES_REQUIRED tools_run LABELS integration)
# The same files opened by ParaView itself, with both its XDMF readers (xdmf2
# and Xdmf3): every declared array must load (tools/check_paraview.py).
# Catches: files that parse but that the real client cannot read, such as the
# vectors of a 2-D plane in the xdmf2 reader. Only where ParaView is installed
# (Debian's paraview and python3-paraview); skipped without it.
find_program(CAPSFLOW_PVBATCH pvbatch)
if(CAPSFLOW_PVBATCH)
  add_test(NAME tools.paraview COMMAND ${CAPSFLOW_PVBATCH} ${T}/check_paraview.py ${TOOLS_RUN})
  add_test(NAME tools.paraview_volume COMMAND ${CAPSFLOW_PVBATCH} ${T}/check_paraview.py ${TOOLS_VOLUME_RUN})
  set_tests_properties(tools.paraview tools.paraview_volume PROPERTIES FIXTURES_REQUIRED tools_run LABELS integration)
else()
  message(STATUS "pvbatch not found: the ParaView reader tests (tools.paraview*) are not added")
endif()
