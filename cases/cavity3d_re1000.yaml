# Lid-driven cubic cavity at Re = 1000: the lid (z_hi) slides in +x at speed 1.
name: cavity3d_re1000

domain:
  dimension: 3
  lo: [0, 0, 0]
  hi: [1, 1, 1]

mesh:
  cubes: [4, 4, 4]     # 4^3 cubes of 8^3 cells: a 32^3 grid
  cells_per_cube: 8

fluid:
  density: 1
  viscosity: 0.001

boundary:              # faces not listed are no-slip walls
  z_hi: {type: wall, velocity: [1, 0, 0]}

time:
  end: 20
  cfl: 0.5

poisson:
  solver: multigrid

output:
  directory: output/cavity3d_re1000
  every_time: 1
  fields: [velocity, pressure]
