# A bed whose deep grains freeze (freeze_force so large that every deep, slow,
# touching grain qualifies), checkpointed at its end; core_frozen_restart then
# continues it with freezing off and checks that no flag survives the restart.
slsdem: 1
scene:
  domain: {min: [0, 0, 0], max: [0.3e-3, 0.3e-3, 1.0e-3]}
  boundaries: {x: periodic, y: periodic, z: wall}
  gravity: [0, 0, -9.81]
  materials:
    pa12: {include: ../../../pipelines/materials/pa12.yaml}
  bed:
    - lattice: {material: pa12, radius: 25.0e-6, spacing: 50.0e-6,
                region: {min: [0, 0, 0], max: [0.3e-3, 0.3e-3, 0.6e-3]}}
modules:
  dynamics.dem: {law: hertz, freeze_depth: 3.0, freeze_force: 1.0e6, freeze_interval: 10}
outputs:
  file: frozen_restart.h5
  frames: {every: 1.0e-5, fields: [dynamics.dem.frozen]}
  checkpoint: {file: frozen_restart.ckpt.h5, every: 1.0e-5}
run: {end_time: 2.0e-5, dt_max: 1.0e-5}
