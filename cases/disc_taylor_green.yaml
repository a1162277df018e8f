# Soft disc in a Taylor-Green vortex (docs/verification.md S4; Jain, Kamrin & Mani
# 2019, section 4.4): an initially unstrained neo-Hookean disc in the centre of
# a free-slip unit box, set spinning by the vortex; kinetic energy goes into
# strain energy and back while viscosity slowly dissipates it.
#
# The benchmark's initial velocity in the unit square [0, 1]^2 is
#   u = U0 k sin(kx) cos(ky),  v = -U0 k cos(kx) sin(ky),  k = 2 pi, U0 = 0.05.
# `initial` does not have this form (taylor_green is the F1 vortex
# u = -A cos(kx) sin(ky), v = A sin(kx) cos(ky)), so in the benchmark's own
# coordinates it is not expressible yet. It is the F1 vortex in coordinates
# shifted by (-1/4, +1/4): with xi = x - 1/4, eta = y + 1/4 and A = -U0 k,
#   -A cos(k xi) sin(k eta) = U0 k sin(kx) cos(ky),
#    A sin(k xi) cos(k eta) = -U0 k cos(kx) sin(ky).
# This file therefore uses the translated box [-1/4, 3/4] x [1/4, 5/4] with the
# disc at (1/4, 3/4), which is the benchmark's (0.5, 0.5). Subtract (-1/4, 1/4)
# from positions to compare. (The S4 smoke test, tests/solid/test_benchmarks.cpp,
# moves this file's box back with --set-style overrides and sets the velocity
# with Simulation::setVelocity instead.)
name: disc_taylor_green

domain:
  dimension: 2
  lo: [-0.25, 0.25]
  hi: [0.75, 1.25]

mesh:
  cubes: [4, 4]        # 128^2 cells
  cells_per_cube: 32

fluid:
  density: 1
  viscosity: 0.001

boundary:              # free-slip walls all round
  x_lo: {type: slip}
  x_hi: {type: slip}
  y_lo: {type: slip}
  y_hi: {type: slip}

initial:
  velocity: taylor_green
  amplitude: -0.3141592653589793   # -U0 k
  wavenumber: 6.283185307179586    # k = 2 pi

solids:
  - name: disc
    shape: {type: circle, center: [0.25, 0.75], radius: 0.2}
    material:
      density: 1
      shear_modulus: 1
      viscosity: 0       # mu_s = 0: all dissipation is in the fluid
    particles_per_cell: 2

time:
  end: 1
  cfl: 0.5

poisson:
  solver: multigrid

output:
  directory: output/disc_taylor_green
  every_time: 0.05
  fields: [velocity, pressure, volume_fraction, particles]
