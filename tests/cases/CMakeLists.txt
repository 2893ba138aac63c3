# End-to-end runs of the scenes in cases/: every scene validates, and the paper's three
# examples, run coarse and for part of their time, behave as the paper describes.
anvil_add_test(paper_cases_test
  SOURCES paper_cases_test.cpp
  LIBS anvil::solver)

file(GLOB_RECURSE anvil_case_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cases/*.yaml)
foreach(case_file IN LISTS anvil_case_files)
  file(RELATIVE_PATH case_name ${PROJECT_SOURCE_DIR}/cases ${case_file})
  add_test(NAME "check_case:${case_name}" COMMAND anvil check ${case_file})
endforeach()

# The real client: a short run of case 3.1 opened by ParaView's pvpython, which checks the
# fields and the particle count and renders a picture.
find_program(ANVIL_XVFB_RUN xvfb-run)
find_program(ANVIL_PVPYTHON pvpython)
if(ANVIL_XVFB_RUN AND ANVIL_PVPYTHON)
  set(run_dir ${CMAKE_CURRENT_BINARY_DIR}/plate_wave_short)
  add_test(NAME pvpython_reads_plate_wave_run
    COMMAND ${CMAKE_COMMAND} -E env
      bash -c "set -e; rm -rf '${run_dir}'; '$<TARGET_FILE:anvil>' run '${PROJECT_SOURCE_DIR}/cases/plate_wave.yaml' --out '${run_dir}' --end-time 20e-6 --spacing-factor 2 >/dev/null; '${PROJECT_SOURCE_DIR}/tools/render' '${run_dir}' --check --expect-particles $(python3 -c \"import json,sys; print(json.load(open(sys.argv[1]))['particles'])\" '${run_dir}/summary.json') --expect-fields velocity,density,pressure,von_mises,stress,plastic_strain,boundary,contact_force --expect-targets 1 --out '${run_dir}/last.png'")
  set_tests_properties(pvpython_reads_plate_wave_run PROPERTIES RESOURCE_LOCK xvfb TIMEOUT 300)
endif()

# Ctrl-C: a last frame, the summary, exit code 130.
add_test(NAME anvil_run_interrupted
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_run.sh $<TARGET_FILE:anvil>
          ${PROJECT_SOURCE_DIR}/cases/plate_wave.yaml ${CMAKE_CURRENT_BINARY_DIR}/interrupted_run)

anvil_add_test(contact_pressure_test
  SOURCES contact_pressure_test.cpp
  LIBS anvil::solver VTK::CommonCore VTK::CommonDataModel VTK::IOXML)

# A run that goes unstable stops with exit code 3, names the particle and the quantity, and
# writes a summary that says so, keeping the frames written before the failure.
add_test(NAME anvil_run_numerical_failure
  COMMAND bash -c "out='${CMAKE_CURRENT_BINARY_DIR}/unstable_run'; rm -rf \"$out\"; '$<TARGET_FILE:anvil>' run '${CMAKE_CURRENT_SOURCE_DIR}/unstable_fixed_step.yaml' --out \"$out\" >/dev/null 2>\"$out.err\"; code=$?; cat \"$out.err\"; [ $code -eq 3 ] || { echo \"expected exit code 3, got $code\"; exit 1; }; grep -q 'numerical failure at t = .* particle [0-9]* of body .block. at' \"$out.err\" && python3 -c \"import json,sys; s=json.load(open(sys.argv[1])); assert s['failure'].startswith('numerical failure'), s['failure']; assert s['frames'] >= 1\" \"$out/summary.json\"")

# A scene too large for the memory (1.92e7 particles) refused by check, run and estimate
# before any particle is placed; one whose frames cannot fit the disk refused by run.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME anvil_refuses_too_large
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/memory_and_disk.py $<TARGET_FILE:anvil>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/memory_and_disk)
set_tests_properties(anvil_refuses_too_large PROPERTIES TIMEOUT 300)

# Contact through a distance grid against the exact query: accuracy and time (prints).
anvil_add_benchmark(grid_contact_bench
  SOURCES grid_contact_bench.cpp
  LIBS anvil::solver)

# kill -9 after a checkpoint, then --resume: byte for byte the uninterrupted run's files; and
# every way a resume is refused (changed scene or options, truncated, corrupt, missing).
add_test(NAME anvil_run_resume_after_kill
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resume_run.sh $<TARGET_FILE:anvil>
          ${PROJECT_SOURCE_DIR}/cases/plate_wave.yaml ${CMAKE_CURRENT_BINARY_DIR}/resume_run)
set_tests_properties(anvil_run_resume_after_kill PROPERTIES TIMEOUT 300)

# Bodies placed on mesh targets (1 um clear, default contact settings): an elastic bounce
# gains no energy from the start.
anvil_add_test(placed_on_target_test
  SOURCES placed_on_target_test.cpp
  LIBS anvil::solver anvil::geometry)

# tools/compare_runs (numpy and VTK's Python modules: Debian's python3) tells runs with the
# same bits from runs that differ by round-off or by a frame.
find_program(ANVIL_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(ANVIL_DEBIAN_PYTHON)
  add_test(NAME compare_runs_tells_same_from_different
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compare_runs.sh $<TARGET_FILE:anvil> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/compare_runs ${ANVIL_DEBIAN_PYTHON})
  set_tests_properties(compare_runs_tells_same_from_different PROPERTIES TIMEOUT 120)
endif()
