# Distributed runs (a build with ANVIL_MPI): the same frames on 1, 2 and 3 ranks, and every
# rank stopping together with the one-process exit codes.
add_test(NAME anvil_distributed_runs_are_bit_identical
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/distributed_runs.sh ${ANVIL_MPIEXEC} $<TARGET_FILE:anvil>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/distributed_runs)
set_tests_properties(anvil_distributed_runs_are_bit_identical PROPERTIES TIMEOUT 600 LABELS mpi)
