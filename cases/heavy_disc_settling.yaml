# A heavy elastic disc settling in a closed box under gravity until it rests
# on the bottom (docs/verification.md S5, a robustness case: stability, volume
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
  # A disc resting on the floor without a contact model: under the default
  # crank_nicolson viscosity (whose stiffest modes are barely damped at the
  # elastic step) it keeps jittering, mean speed 0.0085 at t = 24 at cfl 0.5
  # and similar at 0.25; the explicit step brings it to rest (docs/method.md).
  viscous_time_integration: explicit

boundary: {}           # no-slip walls all round (faces not listed are walls)

solids:
  - name: disc
    shape: {type: circle, center: [0.5, 1.5], radius: 0.125}
    material:
      density: 2
      shear_modulus: 10
      viscosity: 0.01
    particles_per_cell: 2

# Resting on the floor without contact needs more damping than the default
# 0.1 (docs/verification.md, S5; the film under the disc is not resolved).
# With contact and three settings of the reference map the default damping
# does (scripts/validate.py --only s5_default; docs/verification.md, "S5 with the
# default damping"). Without contact, with
# 0.5 the disc reaches the floor at t ~ 9 and is at rest (mean speed < 1e-3
# for 0.5, the S5 test's rule) from t ~ 17.8; run on to t = 30 it stays there
# (median speed 5e-4, bursts up to 7e-3, volume within 0.23 %). With 0.1 it
# also runs to t = 30 but keeps jittering (median speed 3-6e-3) and loses up
# to 0.9 % of its volume. (With stress_transfer: faces, 0.1 ends in a CFL
# failure at t = 8.06 and 0.5 grows a mode under the disc from t ~ 18.)
solid_model:
  artificial_viscosity: 0.5

time:
  end: 20
  cfl: 0.5

poisson:
  solver: multigrid

output:
  directory: output/heavy_disc_settling
  every_time: 0.1
  fields: [velocity, pressure, volume_fraction, particles]
