# A neo-Hookean soft disc carried around by the Re = 100 lid-driven cavity
# flow (cavity2d_re100.yaml plus one solid).
name: soft_disc_cavity

domain:
  dimension: 2
  lo: [0, 0]
  hi: [1, 1]

mesh:
  cubes: [4, 4]        # 64^2 cells
  cells_per_cube: 16

fluid:
  density: 1
  viscosity: 0.01

boundary:              # faces not listed are no-slip walls
  y_hi: {type: wall, velocity: [1, 0]}

solids:
  - name: disc
    shape: {type: circle, center: [0.6, 0.5], radius: 0.2}
    material:
      density: 1         # neutrally buoyant
      shear_modulus: 0.1
      viscosity: 0.01
    particles_per_cell: 2

time:
  end: 8
  cfl: 0.5

poisson:
  solver: multigrid

output:
  directory: output/soft_disc_cavity
  every_time: 0.1
  fields: [velocity, pressure, volume_fraction, particles]

monitors:
  every_steps: 20
  progress_every: 1000
