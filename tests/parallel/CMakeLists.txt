# Distributed runs (a build with ANVIL_MPI): the same frames on 1, 2 and 3 ranks, and every
# rank stopping together with the one-process exit codes.
# tools/compare_runs needs Debian's python3 (numpy, and VTK's modules from ParaView).
find_program(ANVIL_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME anvil_distributed_runs_are_bit_identical
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/distributed_runs.sh ${ANVIL_MPIEXEC} $<TARGET_FILE:anvil>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/distributed_runs ${ANVIL_DEBIAN_PYTHON})
set_tests_properties(anvil_distributed_runs_are_bit_identical PROPERTIES TIMEOUT 600 LABELS mpi)

# A mesh read by rank 0 alone: the same body and target on every rank, one error for a
# broken file (a GoogleTest program that runs whole under mpirun, not test by test).
add_executable(parallel_read_once_test read_once_test.cpp)
target_link_libraries(parallel_read_once_test PRIVATE anvil::solver fmt::fmt GTest::gtest)
target_compile_definitions(parallel_read_once_test PRIVATE ANVIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
anvil_target_warnings(parallel_read_once_test)
add_test(NAME mesh_read_once_on_3_ranks
  COMMAND ${CMAKE_COMMAND} -E env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
          ${ANVIL_MPIEXEC} --oversubscribe -np 3 $<TARGET_FILE:parallel_read_once_test>)
set_tests_properties(mesh_read_once_on_3_ranks PROPERTIES TIMEOUT 120 LABELS mpi)

# The same read seen from outside: a traced 3-rank run in which one process opens each mesh.
find_program(ANVIL_STRACE strace)
if(ANVIL_STRACE)
  add_test(NAME mesh_files_opened_by_one_rank
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mesh_read_once.sh ${ANVIL_MPIEXEC} $<TARGET_FILE:anvil>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mesh_read_once ${ANVIL_STRACE})
  set_tests_properties(mesh_files_opened_by_one_rank PROPERTIES TIMEOUT 120 LABELS mpi)
endif()

# The real client on a distributed run: case 3.1 over 3 ranks opened by ParaView's pvpython
# (tools/render --check), which checks the particle count, the fields and the target, and
# renders the last frame.
find_program(ANVIL_XVFB_RUN xvfb-run)
find_program(ANVIL_PVPYTHON pvpython)
if(ANVIL_XVFB_RUN AND ANVIL_PVPYTHON)
  set(run_dir ${CMAKE_CURRENT_BINARY_DIR}/plate_wave_3_ranks)
  add_test(NAME pvpython_reads_a_3_rank_run
    COMMAND ${CMAKE_COMMAND} -E env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
      bash -c "set -e; rm -rf '${run_dir}'; '${ANVIL_MPIEXEC}' --oversubscribe -np 3 '$<TARGET_FILE:anvil>' run '${PROJECT_SOURCE_DIR}/cases/plate_wave.yaml' --out '${run_dir}' --end-time 20e-6 --threads 1 >/dev/null; python3 -c \"import json,sys; assert json.load(open(sys.argv[1]))['distributed']['ranks'] == 3\" '${run_dir}/summary.json'; '${PROJECT_SOURCE_DIR}/tools/render' '${run_dir}' --check --expect-particles $(python3 -c \"import json,sys; print(json.load(open(sys.argv[1]))['particles'])\" '${run_dir}/summary.json') --expect-fields velocity,density,pressure,von_mises,stress,plastic_strain,boundary,contact_force --expect-targets 1 --out '${run_dir}/last.png'")
  set_tests_properties(pvpython_reads_a_3_rank_run PROPERTIES RESOURCE_LOCK xvfb TIMEOUT 300 LABELS mpi)
endif()
