# A target mesh file whose name is longer than the system allows.
dimension: 3
units: mm
time:
  end: 1.0e-5
output:
  interval: 5.0e-6
materials:
  steel:
    density: 7850
    shear_modulus: 77.0e9
    eos: {type: mie_gruneisen, c0: 4580, s: 1.49, gamma0: 2.02}
    strength: {type: perfectly_plastic, yield_stress: 600.0e6}
bodies:
  block:
    material: steel
    shape: {type: box, min: [0, 1, 0], max: [20, 11, 10]}
    spacing: 2
targets:
  die:
    shape: {type: mesh, file: dddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddd.stl, units: mm}
effects:
  energy: true
  contact: true
