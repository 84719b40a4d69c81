# Two PA12 grains (r = 25 um, thesis Table III-6.1: 1030 kg/m^3, 800 MPa, nu 0.38)
# placed overlapping by 0.3 um between two x walls 5 um away, without gravity:
# the overlap pushes them apart (flight 1), each rebounds from its wall
# (flight 2, restitution of the Hertz-Tsuji wall contact), they meet head-on
# in the middle and rebound from each other (flight 3, restitution of the
# grain-grain contact; their centre of mass is at rest, so each grain's speed
# ratio is e). diagnostics.rebound follows grain 1 (the right one) and reports
# restitution_1 (wall) and restitution_2 (grain-grain); the contact law is
# built to give the material's restitution at any speed, so both have the exact
# target e = 0.5. The accuracy knob is dynamics.dem.dt_fraction (docs/accuracy.md):
#   slsdem study tests/validation/dynamics_rebound/rebound.yaml --jobs 1 \
#     --vary modules.dynamics.dem.dt_fraction=0.04,0.02,0.01,0.005,0.0025,0.00125,0.000625 \
#     --metric diagnostics.rebound.restitution --reference 0.5
slsdem: 1
scene:
  domain: {min: [0, 0, 0], max: [109.7e-6, 60.0e-6, 60.0e-6]}
  boundaries: {x: wall, y: open, z: open}
  gravity: [0, 0, 0]
  materials:
    pa12: {include: ../../../pipelines/materials/pa12.yaml, restitution: 0.5}
  bed:
    - {material: pa12, particles: [[30.0e-6, 30.0e-6, 30.0e-6, 25.0e-6], [79.7e-6, 30.0e-6, 30.0e-6, 25.0e-6]]}
modules:
  dynamics.dem: {}
  diagnostics.rebound: {particle: 1}
run: {end_time: 1.0e-4, dt_max: 2.0e-6}
