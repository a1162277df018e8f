# Lid-driven cavity in the unit square at Re = 1000 (Ghia et al. 1982), 128^2.
# Reaches its steady state by t ~ 50.
name: cavity2d_re1000

domain:
  dimension: 2
  lo: [0, 0]
  hi: [1, 1]

mesh:
  cubes: [4, 4]        # 128^2 cells
  cells_per_cube: 32

fluid:
  density: 1
  viscosity: 0.001

boundary:
  y_hi: {type: wall, velocity: [1, 0]}

time:
  end: 50
  cfl: 0.5

output:
  directory: output/cavity2d_re1000
