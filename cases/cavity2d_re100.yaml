# Lid-driven cavity in the unit square at Re = rho U L / mu = 100.
# The lid (y_hi) slides in +x at speed 1; the other walls are at rest.
name: cavity2d_re100

domain:
  dimension: 2
  lo: [0, 0]
  hi: [1, 1]

mesh:
  cubes: [4, 4]        # 4 x 4 cubes of 16^2 cells: a 64^2 grid, dx = 1/64
  cells_per_cube: 16

fluid:
  density: 1
  viscosity: 0.01

boundary:              # faces not listed are no-slip walls
  y_hi: {type: wall, velocity: [1, 0]}

time:
  end: 30              # long enough to reach the steady state
  cfl: 0.5

poisson:
  solver: multigrid

output:
  directory: output/cavity2d_re100
  every_time: 1
  fields: [velocity, pressure]
