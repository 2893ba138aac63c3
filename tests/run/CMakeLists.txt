# The run layer (src/anvil/run/). anvil estimate: frames and steps as the run has them, its
# wall time roughly, and the memory and disk verdicts.
anvil_add_test(run_estimate_test SOURCES estimate_test.cpp LIBS anvil::solver)
# The quasi-static bound of mass-scaled runs: the elastic ramp skipped, a dynamic press warned.
anvil_add_test(run_quasi_static_test SOURCES quasi_static_test.cpp LIBS anvil::solver)
# The vector code in use is named by --version; ANVIL_ISA forces one, and an unknown name is
# refused with exit code 2 and the names it takes.
add_test(NAME anvil_version_names_the_vector_code
         COMMAND ${CMAKE_COMMAND} -E env ANVIL_ISA=generic $<TARGET_FILE:anvil> --version)
set_tests_properties(anvil_version_names_the_vector_code PROPERTIES
  PASS_REGULAR_EXPRESSION "vector code: generic \\(x86-64 baseline, SSE2\\)")
add_test(NAME anvil_refuses_an_unknown_vector_code
         COMMAND sh -c "out=$(ANVIL_ISA=sse9 \"$0\" --version 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q \"ANVIL_ISA='sse9': use generic, avx2 or avx512\""
                 $<TARGET_FILE:anvil>)
