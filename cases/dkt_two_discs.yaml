# Two discs settling one above the other in a closed channel: drafting,
# kissing and tumbling (the set-up as commonly quoted from Glowinski et al.
# 2001, in cgs units: channel 2 x 8, discs of diameter 0.2 at (1, 7.2) and
# (1, 6.8), density 1.01 in a fluid of density 1 and viscosity 0.01,
# g = 981). The upper disc starts 0.001 left of the axis: the aligned pair is
# unstable, and a given offset tumbles at a reproducible time where round-off
# alone would pick one. The discs are elastic, G = 50: the loads on them
# (their excess weight, the dynamic pressure, ~2 dyn/cm^2) strain them by a
# few per cent; contact keeps them apart. docs/verification.md, "Drafting,
# kissing and tumbling"; scripts/validate.py --only dkt runs it and a softer pair.
name: dkt_two_discs

domain:
  dimension: 2
  lo: [0, 0]
  hi: [2, 8]

mesh:
  cubes: [4, 16]       # 128 x 512 cells, h = 1/64: 12.8 cells per diameter
  cells_per_cube: 32

fluid:
  density: 1
  viscosity: 0.01
  gravity: [0, -981]

boundary: {}           # no-slip walls all round

solids:
  - name: lower
    shape: {type: circle, center: [1, 6.8], radius: 0.1}
    material:
      density: 1.01
      shear_modulus: 50
      viscosity: 0.01
    particles_per_cell: 2
  - name: upper
    shape: {type: circle, center: [0.999, 7.2], radius: 0.1}   # 0.001 off the axis: see above
    material:
      density: 1.01
      shear_modulus: 50
      viscosity: 0.01
    particles_per_cell: 2

contact:
  range: 1

time:
  end: 4
  cfl: 0.5

poisson:
  solver: multigrid

monitors:
  every_steps: 10

output:
  directory: output/dkt_two_discs
  every_time: 0.1
  fields: [velocity, pressure, volume_fraction, particles]
