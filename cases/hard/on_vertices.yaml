# Hard case 6: particles that start exactly on mesh vertices and edges. The bottom layer of
# a steel block lies in the top face of meshes/cube.obj (z = 50 mm) over the cube's corner
# (50, 50, 50): one particle sits on that vertex, eight on each of the two top edges
# meeting there, others on the top face and on its diagonal (an edge inside a flat face)
# and eight more beyond the edges. A query point on the surface has no direction x - x_c, so
# the normal must come from the pseudo-normal of the vertex or edge. These particles start
# half a spacing deep (delta = R, eq (26)), which the paper's penalty would meet with E/3 and
# throw off at about 70 m/s; the scene allows that initial depth (contact.initial_penetration)
# and only what goes beyond it is penalised.
# 3-D, x, y in [30, 70], z in [50, 70] mm at spacing 5 mm (9 x 9 x 5 = 405 particles),
# moving down at 5 m/s, 30 us.
name: on_vertices
dimension: 3
units: mm
time:
  end: 30.0e-6
output:
  interval: 5.0e-6
materials:
  steel:  # Table 1 of the paper
    density: 7850
    shear_modulus: 77.0e9
    eos: {type: mie_gruneisen, c0: 4580, s: 1.49, gamma0: 2.02}
    strength: {type: perfectly_plastic, yield_stress: 600.0e6}
bodies:
  block:
    material: steel
    # box cells are centred: 9 cells of 5 mm over [27.5, 72.5] put particles at 30, 35, ..., 70
    shape: {type: box, min: [27.5, 27.5, 47.5], max: [72.5, 72.5, 72.5]}
    spacing: 5.0
    velocity: [0, 0, -5]
targets:
  cube:
    shape: {type: mesh, file: ../../meshes/cube.obj, units: mm}
effects:
  energy: true
  viscosity: {alpha: 1.0, beta: 2.0}
  correction: true
  boundary: {threshold: 0.85}
  contact: {initial_penetration: allow}
