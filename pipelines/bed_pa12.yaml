# Powder bed of the thesis (Liu 2017, III-6.3, Table III-6.1, Fig. III-6.4):
# 16000 PA12 grains of 50 um poured into a 2 x 2 x 2 mm box and settled, then
# a new 300 um layer rained from an insertion volume above the bed.
# E = 800 MPa, nu = 0.38, rho = 1030 kg/m^3 (materials/pa12.yaml); the
# thesis's restitution and friction are not stated: 0.5 and 0.5 here.
# Cost: the contact step follows the collisions (step: adaptive); the pour
# (0-20 ms) takes ~3.1e5 sub-steps at dt_fraction 0.05, 280-840 CPU-s
# depending on the machine, several times more at the default 0.01
# (docs/performance-dynamics.md, "End to end"). For a quick look:
#   slsdem run pipelines/bed_pa12.yaml --set run.end_time=1.0e-3
slsdem: 1
scene:
  domain: {min: [0, 0, 0], max: [2.0e-3, 2.0e-3, 2.0e-3]}
  boundaries: {x: periodic, y: periodic, z: wall}
  gravity: [0, 0, -9.81]
  materials:
    pa12:
      include: materials/pa12.yaml
      restitution: 0.5
      friction: 0.5
  bed:
    # loose random column (packing fraction ~0.3) that falls onto the floor
    - random: {material: pa12, radius: 25.0e-6, count: 16000,
               region: {min: [0, 0, 0.0], max: [2.0e-3, 2.0e-3, 0.9e-3]}}
process:
  layers:
    - {time: 2.0e-2, thickness: 300.0e-6, material: pa12}
modules:
  dynamics.deposit: {distribution: monodisperse, diameter: 50.0e-6, packing_fraction: 0.55,
                     insert_fraction: 0.2}
  dynamics.dem: {law: hertz, tangential: true, impact_speed: 0.5, freeze_depth: 8.0}
outputs:
  file: bed_pa12.h5
  frames: {every: 5.0e-3, fields: [position, radius, velocity, dynamics.dem.frozen]}
  series: {every: 1.0e-4}
run: {end_time: 4.0e-2, dt_max: 1.0e-4, seed: 1}
