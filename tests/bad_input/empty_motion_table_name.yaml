# A motion table whose file is named by empty text.
dimension: 2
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
    shape: {type: box, min: [0, 1], max: [20, 11]}
    spacing: 1
    velocity: [0, -100]
targets:
  floor:
    shape: {type: plane, point: [0, 0], normal: [0, 1]}
    motion: {type: table, file: ""}
effects:
  energy: true
  contact: true
