# Quick validation runs: each case of cases/validation/ coarser than its scene file (twice;
# the Taylor bars four times), through the real CLI, checked by tools/validate --quick
# against the published references with the looser tolerances listed in
# tools/anvil_validate/cases.py (each case's quick tolerances), each run well under a
# minute. Why looser: at half the resolution
#   elastic_bar: none: 8 particles across, the corrected kernel with the consistent force
#     gives plateau stress -0.2 %, duration -0.9 %, rebound -1.6 % (full resolution +0.7 %,
#     -0.9 %, -1.5 %), so the full 3 %, 3 %, 3 %;
#   hertz_cylinder: the contact semi-width is 1.5 spacings, the penalty compliance is a
#     larger share of the approach: duration +6.2 % (10 %), restitution 0.929 (>= 0.90).
# The copper Taylor bars run four times as coarse (D0/4: 2 rings, 12 particles a layer, ~160
# particles, about a second), the steel bar twice (D0/8, ~2000 particles, about 20 s on one
# thread: its peak plastic strain is at the foot's rim, which D0/4 does not resolve). With
# the scenes' scheme (consistent force, compression switch) on rings, with the implicit
# Johnson-Cook map, measured: copper lengths +8.1 .. +12.7 % (+2.2 .. +5.0 % over the
# converged FE bar of tools/taylor_fe, checked with the same 15 %), footprints -15.7 .. -0.4 %;
# steel length +1.3 %, footprint -14.4 %, peak plastic strain 1.08 (-41 %; one particle's
# value, rising with each halving: 1.08, 1.54 at D0/8, D0/16). The bounds, length 15 %, footprint 30 %, peak strain 50 %, leave room
# for honest changes and still fail a bar that does not yield (length +57 %, peak 0), goes
# through the anvil or does not spread (footprint about D0: -44 %), or a strength off by a
# factor of two (length about +20 %). The Zerilli-Armstrong copper bars run as the Johnson-Cook
# ones (measured at D0/4: +2.0 .. +3.9 % over their FE bars). The outline rows (RMS and largest
# relative radius difference against the experiment's and the FE bar's outline, W at 0.2 L0)
# are bounded by 15 %, 30 % and 15 %; measured: RMS 2.2 .. 6.3 %, largest -5.2 .. -21.9 % (at
# the face, where two rings make the D0/4 foot), W -4.2 .. +4.2 %. A foot that does not spread
# misses the 30 % at 190 m/s (the undeformed radius is 44 % under the test's at the face).
# upsetting_frictionless runs twice as coarse (8 particles across the billet, 400 particles)
# and stops at 1.3 ms, a true strain of 0.14 (4300 steps, about 20 s on one thread): from
# about 1.35 ms the layers the two dies cut start to overlap in this coarse billet (the run
# warns: contact.spread needs a part about 4h thick) and the spread force grows too large
# (+4 % by a true strain of 0.22, +35 % at the end; cases/validation/README.md, "Frictionless
# upsetting: the die layers"). Measured: top-die force against homogeneous compression RMS
# 1.3 %, largest +1.8 %, kinetic/internal energy 0.13 % over the compared stroke. The bounds
# are the full run's, 3 %: they fail a billet without hardening (perfectly plastic at
# Johnson-Cook's A: over 25 % low by a true strain of 0.14), an error of the rate term alone
# (6-7 %) and the die layers of the paper's contact (spread: none: largest -16.5 % at this
# spacing); the heating's error (under 2 % by 0.14) is the full run's to catch.
# The full-resolution table is cases/validation/results.md, written by tools/validate.
find_program(ANVIL_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ANVIL_DEBIAN_PYTHON)
  return()
endif()
foreach(case IN ITEMS elastic_bar hertz_cylinder taylor_copper_190 taylor_copper_146 taylor_copper_130
                     taylor_copper_za_190 taylor_copper_za_146 taylor_copper_za_130 taylor_42crmo4_287
                     upsetting_frictionless)
  add_test(NAME "validation_quick:${case}"
    COMMAND ${ANVIL_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/validate --quick --case ${case}
            --anvil $<TARGET_FILE:anvil> --out ${CMAKE_CURRENT_BINARY_DIR}/${case}
            --results ${CMAKE_CURRENT_BINARY_DIR}/${case})
  set_tests_properties("validation_quick:${case}" PROPERTIES LABELS validation TIMEOUT 120)
endforeach()
# The penetration study, quick: each mesh target at K = 1 and 2 against
# its analytic twin, the same body and tolerances as the full study (tools/validate).
foreach(shape IN ITEMS sphere cylinder wave wedge)
  add_test(NAME "validation_quick:penetration_${shape}"
    COMMAND ${ANVIL_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/validate --quick --case penetration_${shape}
            --anvil $<TARGET_FILE:anvil> --out ${CMAKE_CURRENT_BINARY_DIR}/penetration
            --results ${CMAKE_CURRENT_BINARY_DIR}/penetration_${shape})
  set_tests_properties("validation_quick:penetration_${shape}" PROPERTIES LABELS validation TIMEOUT 120)
endforeach()
# The independent axisymmetric finite-element Taylor bar (tools/taylor_fe) checks itself on
# an elastic bar (rho c v, 2L/c; Mie-Gruneisen copper and linear-EOS steel) and a homogeneous
# Johnson-Cook and Zerilli-Armstrong compression; its runs are the Taylor bars' code-to-code
# reference (cases/validation/fe_reference.md).
add_test(NAME validation_fe_reference_check
  COMMAND ${ANVIL_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/taylor_fe --check)
set_tests_properties(validation_fe_reference_check PROPERTIES LABELS validation TIMEOUT 120)
# The validation package itself (tools/anvil_validate): rows, the table's round trip, the
# reading of a hand-made run folder, the upsetting oracle on closed-form paths and the
# generated sections written below validation.md's marker.
add_test(NAME validation_module_unit
  COMMAND ${ANVIL_DEBIAN_PYTHON} -m unittest -v anvil_validate_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(validation_module_unit PROPERTIES LABELS validation TIMEOUT 60
  ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/tools;PYTHONDONTWRITEBYTECODE=1")
