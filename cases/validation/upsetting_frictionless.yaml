# Validation: cold upsetting of a steel cylinder between flat rigid dies, frictionless (3-D).
# A billet 10 mm in diameter and 10 mm high stands on a static flat die (z = 0); a flat top
# die, 1 um above it, moves down at 1 m/s and presses it to half its height (5 mm stroke,
# true strain ln 2 = 0.69). No friction: contact is the normal penalty only.
# Reference (theory): without friction at the dies a cylinder stays a cylinder and every
# point sees the same uniaxial compression. With H = H0 - v (t - t0) after first contact at
# t0, the true strain is ln(H0/H), the strain rate v/H, the area A0 H0/H (constant volume),
# the temperature rises adiabatically by dT = beta sigma deps/(rho cp), and the die force is
# F = sigma A, sigma the Johnson-Cook flow stress at that strain, rate and temperature.
# tools/anvil_validate/upsetting.py integrates that path from the constants of the run's
# scene.resolved.yaml.
# Material: AISI 4340 steel, Johnson-Cook constants of G. R. Johnson and W. H. Cook,
# "Fracture characteristics of three metals subjected to various strains, strain rates,
# temperatures and pressures", Eng. Fract. Mech. 21 (1985) 31-48, Table 1 (also their 1983
# Ballistics paper): A 792 MPa, B 510 MPa, n 0.26, C 0.014, m 1.03, reference rate 1/s,
# melt 1793 K; rho 7830 kg/m^3, cp 477 J/(kg K) from the same table; room temperature
# 293.15 K (ours, also the initial temperature). E 200 GPa,
# nu 0.29 (handbook values for 4340), linear EOS (bulk modulus from E and nu), Taylor-Quinney
# 0.9 (Anvil's default; the source gives none). At 1 m/s the strain rate runs from 100 to
# 200 /s, so the rate term lifts the stress by 6.4-7.4 %; the adiabatic heating (193 K by
# the end) takes 12 % off it; the hardening adds 58 % to A at the end. Each is well above
# the tolerance: without the rate term the end force would be 6 % lower, without heating
# 14 % higher, without hardening 34 % lower.
# Mass scaling (effects.mass_scaling, target_dt 0.3 us, about 6 times the stable step
# without it): the billet's inertia is scaled about 38-fold (the added mass is 37 times the
# billet's at this spacing, 9 times at the quick run's; summary.json
# bodies.billet.added_mass), waves run 6 times slower and still cross the billet over 400
# times during the stroke. The die's sudden start sends a stress wave of rho c v sqrt(s),
# about 240 MPa, under the yield stress. With target_dt 0.6 us (151-fold, a 550 MPa wave)
# the step count halves but the force right after yield dips to -3.0 % of the homogeneous
# one (at a true strain of 0.025, where the ringing has not died down), on the tolerance's
# line; at 0.3 us the largest difference is +2.2 %. The run's own quasi-static figure
# (summary.json quasi_static, and its warning) takes every frame the die presses in, the
# elastic ramp included, where the internal energy is still nearly nothing (5-6 % there);
# the check takes the compared stroke.
# Checked by tools/validate (tools/validate --case upsetting_frictionless; the quick version,
# twice as coarse: tools/validate --quick --case upsetting_frictionless, or ctest -R
# validation_quick:upsetting): the top die's force (history.csv top_die_fz) against F from a
# true strain of 0.02 on (below it: the elastic ramp, the billet yields at sigma/E = 0.4 %,
# the penalty's compliance and the start's stress wave), RMS and largest relative difference
# within 3 %; kinetic over internal energy under 5 % over the compared stroke (the run is
# quasi-static). Reported: the barrel (the spread of the side's radius along the final
# height, over R0 sqrt(H0/H); 0 for a straight side) and the added mass.
# Spacing 0.625 mm, 16 particles across (3216 particles on rings, each ring its annulus'
# exact area, so the billet has its nominal area A0 and mass); the scheme of the Taylor bars
# (the kernel correction with the consistent internal force, the viscosity's compression
# switch, boundary detection, penalty contact) with the contact force shared out over the
# particle layers under each die (contact.spread: kernel, docs/method.md section 6). With
# the paper's contact instead (spread: none; figures at target_dt 0.6 us) the layer on each
# die carries about half the stress of the billet, and the rest of its state goes into a
# membrane tension that holds
# the faces back as friction would: the side barrels (spread 8.9 %), the plastic strain next
# to the dies stays at 0.5 against 0.75 in the middle, and the force misses the tolerance
# (RMS 4.5 %, largest -15.6 %). A frame every 50 um of stroke.
name: upsetting_frictionless
dimension: 3
units: mm
time:
  end: 5.001e-3
output:
  interval: 50.0e-6
materials:
  steel_4340:
    density: 7830
    youngs_modulus: 200.0e9
    poisson_ratio: 0.29
    eos: {type: linear}
    strength:
      type: johnson_cook
      A: 792.0e6
      B: 510.0e6
      n: 0.26
      C: 0.014
      m: 1.03
      reference_strain_rate: 1.0
      melt_temperature: 1793
      room_temperature: 293.15
    specific_heat: 477
    taylor_quinney: 0.9
    initial_temperature: 293.15
bodies:
  billet:
    material: steel_4340
    shape: {type: cylinder, center: [0, 0, 5.0005], radius: 5, length: 10}
    spacing: 0.625
    h_over_spacing: 1.5
    lattice: rings
targets:
  bottom_die:
    shape: {type: plane, point: [0, 0, 0], normal: [0, 0, 1]}
  top_die:
    shape: {type: plane, point: [0, 0, 10.0015], normal: [0, 0, -1]}
    motion: {type: velocity, velocity: [0, 0, -1.0]}
effects:
  energy: true
  heating: true
  viscosity: {switch: compression}
  correction: {momentum: consistent}
  boundary: {threshold: 0.85}
  contact: {spread: kernel}
  mass_scaling: {target_dt: 3.0e-7}
