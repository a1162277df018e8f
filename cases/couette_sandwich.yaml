# Oscillating Couette sandwich (docs/verification.md S1; Sugiyama et al. 2011, first
# test): an elastic slab |y| < 0.5 between two fluid layers, walls y = +-1
# moving in x with +-sin(pi t). Periodic in x. h = 1/32.
name: couette_sandwich

domain:
  dimension: 2
  lo: [0, -1]
  hi: [0.25, 1]

mesh:
  cubes: [1, 8]
  cells_per_cube: 8

fluid:
  density: 1
  viscosity: 1

boundary:
  x_lo: {type: periodic}
  x_hi: {type: periodic}
  y_lo: {type: wall, velocity: [-1, 0], oscillation: 3.141592653589793}
  y_hi: {type: wall, velocity: [1, 0], oscillation: 3.141592653589793}

solids:
  - name: slab
    shape: {type: slab, axis: y, from: -0.5, to: 0.5}
    material:
      density: 1
      shear_modulus: 5
      viscosity: 0
    particles_per_cell: 2

time:
  end: 16.8
  cfl: 0.9

output:
  directory: output/couette_sandwich
