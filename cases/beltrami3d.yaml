# Ethier-Steinman Beltrami flow in [-1, 1]^3 (docs/verification.md F2): the exact
# solution sets the initial field and the Dirichlet velocity on every face.
name: beltrami3d

domain:
  dimension: 3
  lo: [-1, -1, -1]
  hi: [1, 1, 1]

mesh:
  cubes: [4, 4, 4]     # 32^3 cells
  cells_per_cube: 8

fluid:
  density: 1
  viscosity: 0.1

boundary:
  x_lo: {type: inflow, profile: exact}
  x_hi: {type: inflow, profile: exact}
  y_lo: {type: inflow, profile: exact}
  y_hi: {type: inflow, profile: exact}
  z_lo: {type: inflow, profile: exact}
  z_hi: {type: inflow, profile: exact}

initial:
  velocity: ethier_steinman
  amplitude: 0.7853981633974483   # a = pi/4
  wavenumber: 1.5707963267948966  # d = pi/2

time:
  end: 0.1
  cfl: 0.3

output:
  directory: output/beltrami3d
