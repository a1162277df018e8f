# Decaying Taylor-Green vortex on the doubly periodic square [0, 2 pi]^2.
# The exact solution decays as exp(-2 nu t) (nu = mu / rho), which makes this
# a convergence test for the fluid solver.
name: taylor_green2d

domain:
  dimension: 2
  lo: [0, 0]
  hi: [6.283185307179586, 6.283185307179586]

mesh:
  cubes: [4, 4]        # 64^2 cells
  cells_per_cube: 16

fluid:
  density: 1
  viscosity: 0.05

boundary:              # periodic must be set on both faces of an axis
  x_lo: {type: periodic}
  x_hi: {type: periodic}
  y_lo: {type: periodic}
  y_hi: {type: periodic}

initial:               # u = -cos x sin y, v = sin x cos y
  velocity: taylor_green
  amplitude: 1
  wavenumber: 1

time:
  end: 0.2
  dt: 0.002            # fixed step, so errors can be compared across runs

poisson:
  solver: multigrid

output:
  directory: output/taylor_green2d
  every_time: 0.05
  fields: [velocity, pressure, divergence]
