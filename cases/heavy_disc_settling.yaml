# A heavy elastic disc settling in a closed box under gravity until it rests
# on the bottom (BENCHMARKS.md S5, a robustness case: stability, volume
# conservation, no particle below y = 0). Density ratio 2, G = 10.
name: heavy_disc_settling

domain:
  dimension: 2
  lo: [0, 0]
  hi: [1, 2]

mesh:
  cubes: [2, 4]        # 64 x 128 cells
  cells_per_cube: 32

fluid:
  density: 1
  viscosity: 0.01
  gravity: [0, -1]

boundary: {}           # no-slip walls all round (faces not listed are walls)

solids:
  - name: disc
    shape: {type: circle, center: [0.5, 1.5], radius: 0.125}
    material:
      density: 2
      shear_modulus: 10
      viscosity: 0.01
    particles_per_cell: 2

# Resting on the floor needs more damping than the default 0.1 (README, S5;
# there is no contact model, the film under the disc is not resolved). With
# 0.1 the run ends in a CFL failure at t = 8.06 near the floor, 0.2 at
# t = 10.76, 0.3 at t = 13.98; with 0.5 the disc comes to rest (|v| < 1e-3
# from t = 11.4) and a slow mode under it grows again from t ~ 18. With
# solid_model.stress_transfer: cells and 0.5 it comes to rest at t ~ 19 and
# runs to t = 30 (brief bursts, det F within [0.72, 2.13]).
solid_model:
  artificial_viscosity: 0.5

time:
  end: 16
  cfl: 0.5

poisson:
  solver: multigrid

output:
  directory: output/heavy_disc_settling
  every_time: 0.1
  fields: [velocity, pressure, volume_fraction, particles]
