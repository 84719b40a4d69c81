# A settled lattice bed, then one 100 um layer of normally distributed grains
# rained from above (dynamics.deposit) and settling (dynamics.dem).
slsdem: 1
scene:
  domain: {min: [0, 0, 0], max: [0.4e-3, 0.4e-3, 1.0e-3]}
  boundaries: {x: periodic, y: periodic, z: wall}
  gravity: [0, 0, -9.81]
  materials:
    pa12: {include: ../../../pipelines/materials/pa12.yaml}
  bed:
    - lattice: {material: pa12, radius: 25.0e-6, spacing: 50.0e-6, region: {min: [0, 0, 0], max: [0.4e-3, 0.4e-3, 0.1e-3]}}
process:
  layers:
    - {time: 2.0e-4, thickness: 100.0e-6, material: pa12}
modules:
  dynamics.deposit: {distribution: normal, diameter: 50.0e-6, sigma: 5.0e-6}
  # census_interval: the step census (a diagnostic; it changes nothing in the run)
  dynamics.dem: {impact_speed: 0.2, census_interval: 20}
run: {end_time: 4.0e-4, dt_max: 1.0e-4}
