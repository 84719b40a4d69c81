# Ni-alloy balling (thesis IV-4.1, Fig. IV-4.2 to IV-4.4): 130 um Ni-alloy grains
# (thesis: 13909 grains in 8 x 4 x 4 mm; here the simple-cubic lattice 61 x 30 x 8
# = 14640 grains, 1.04 mm deep), surface heat flux of P = 50 W, scanned along x,
# beam radius w = 65 um (1/e^2). The thesis prints 0.65 mm; at 50 W and 0.25 m/s
# that beam cannot melt a 130 um layer even if every joule stayed in it
# (P/(2wv) = 1.5e5 J/m^2 against rho (c dT + L) h ~ 6e5 J/m^2; docs/errata.md),
# and a run with --set process.laser.w=6.5e-4 melts nothing (peak 785 K). Enthalpy phase change at
# T_m = 1475 K with the solid/liquid capacities and conductivities of
# materials/ni_alloy.yaml; viscous (Frenkel/Pokluda) neck growth with the
# approach of the particles (III-7.9). The melt track (grains molten
# at the end of the scan's passage: criterion ever_molten) is measured by
# diagnostics.melt_track in bins of one grain: width profile, mean width and the
# number of break-ups.
#   speeds at 50 W: slsdem sweep pipelines/ni_balling.yaml \
#     --vary process.laser.path[0].speed=0.15,0.25,0.65 --set run.end_time=0.05 --table ni_speed.csv
#   powers at 0.25 m/s: slsdem sweep pipelines/ni_balling.yaml \
#     --vary process.laser.path[0].power=20,50,80 --table ni_power.csv
# No dynamics.dem: grains move only by the sintering approach, which pulls each
# chain of molten grains together into clusters with gaps between them (the
# break-ups of diagnostics.melt_track; docs/scenes.md).
#   without the approach (a continuous track): --set modules.sintering.viscous.approach=false
slsdem: 1
description: Ni-alloy balling, melt-track width and break-ups (thesis IV-4.1)
scene:
  domain: {min: [0, 0, 0], max: [7.93e-3, 3.9e-3, 2.0e-3]}
  boundaries: {x: wall, y: wall, z: wall}
  ambient_temperature: 293.15
  initial_temperature: 293.15
  materials:
    ni: {include: materials/ni_alloy.yaml}
  bed:
    - lattice: {material: ni, radius: 6.5e-5, region: {min: [0, 0, 0], max: [7.93e-3, 3.9e-3, 1.04e-3]}}
process:
  laser:
    w: 6.5e-5
    path:
      - {from: [5.0e-4, 1.95e-3], to: [7.43e-3, 1.95e-3], speed: 0.25, power: 50.0, start: 0.0}
modules:
  radiation.surface_gaussian: {reflectivity: 0.0}
  conduction.contact: {integrator: implicit, phase_change: enthalpy, convection_coefficient: 15.0}
  sintering.viscous: {approach: true}
  diagnostics.melt_track: {criterion: ever_molten, trim: 1.0e-3, bin: 1.3e-4}
  diagnostics.energy_density: {}
run: {end_time: 3.5e-2, dt_max: 5.0e-4}
