# A neo-Hookean soft sphere carried around by the Re = 100 lid-driven cube
# flow (docs/verification.md S3, the 3D twin of soft_disc_cavity.yaml; Lin, Derr &
# Rycroft's RMT3D configuration). The lid z = 1 slides in +x at speed 1.
# The public RMT3D variant uses fluid viscosity 0.001:
#   --set fluid.viscosity=0.001
name: soft_sphere_cube

domain:
  dimension: 3
  lo: [0, 0, 0]
  hi: [1, 1, 1]

mesh:
  cubes: [4, 4, 4]     # 32^3 cells (cells_per_cube: 16 for 64^3)
  cells_per_cube: 8

fluid:
  density: 1
  viscosity: 0.01

boundary:              # faces not listed are no-slip walls
  z_hi: {type: wall, velocity: [1, 0, 0]}

solids:
  - name: sphere
    shape: {type: sphere, center: [0.6, 0.5, 0.5], radius: 0.2}
    material:
      density: 1         # neutrally buoyant
      shear_modulus: 0.1
      viscosity: 0.01
    particles_per_cell: 2

# The default damping (solid_model.artificial_viscosity 0.1) runs to t = 8
# with the default cell transfer of the stress; with stress_transfer: faces
# it needs 0.2 (0.1: a CFL failure at t = 4.98 at 32^3, the sphere pressed
# against the lid; docs/verification.md, S3).

time:
  end: 8
  cfl: 0.5

poisson:
  solver: multigrid

output:
  directory: output/soft_sphere_cube
  every_time: 0.1
  fields: [velocity, pressure, volume_fraction, particles]
