# A dilute suspension of stiff elastic spheres in a wall-driven Couette cell:
# periodic in x and z, walls at y = 0 and 1 moving at -0.5 and +0.5 (shear
# rate 1). Twelve spheres of radius 0.1 (volume fraction 5.0 % of the cell)
# at random positions; capillary number Ca = mu gamma / G = 0.01. The
# effective viscosity is the mean wall shear stress over the imposed rate
# (monitor columns wall_shear_y_lo_x, wall_shear_y_hi_x), to be compared
# with Einstein's 1 + 2.5 phi (docs/verification.md, "Dilute suspension";
# scripts/validate.py --only suspension runs it against Ca).
name: suspension_couette

domain:
  dimension: 3
  lo: [0, 0, 0]
  hi: [1, 1, 1]

mesh:
  cubes: [4, 4, 4]     # 32^3 cells, h = 1/32: 6.4 cells per diameter
  cells_per_cube: 8

fluid:
  density: 1
  viscosity: 0.1       # particle Reynolds number gamma a^2 / nu = 0.1

boundary:
  x_lo: {type: periodic}
  x_hi: {type: periodic}
  z_lo: {type: periodic}
  z_hi: {type: periodic}
  y_lo: {type: wall, velocity: [-0.5, 0, 0]}
  y_hi: {type: wall, velocity: [0.5, 0, 0]}

solids:
  - name: s
    shape: {type: sphere, center: [0, 0, 0], radius: 0.1}
    material:
      density: 1
      shear_modulus: 10
      viscosity: 0.1   # the fluid's: a stiff sphere is a drop of the same viscosity held round
    particles_per_cell: 2
    pack: {arrangement: random, count: 12, seed: 3,
           region: {lo: [0, 0.05, 0], hi: [1, 0.95, 1]}}

contact:
  range: 1

time:
  end: 20
  cfl: 0.5

poisson:
  solver: multigrid

monitors:
  every_steps: 10

partition:
  rebalance_every: 100

output:
  directory: output/suspension_couette
  every_time: 5
  fields: [velocity, volume_fraction, particles]
