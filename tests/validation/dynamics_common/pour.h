/* Pour-and-settle experiment shared by the packing test and the bench:
 * monodisperse spheres rained from a loose random column onto a wall, in a
 * box periodic in x and y, until the bed is static; then the bulk packing
 * fraction far from the floor and the surface. */
#ifndef DEM_POUR_H
#define DEM_POUR_H

#include "dem_harness.h"

typedef struct pour_setup {
  size_t n;       /* particles */
  double lateral; /* box edge in x and y, diameters */
  double radius;  /* m */
  double density, youngs, poisson, restitution, friction;
  double start_fraction; /* packing fraction of the initial random column */
  double dt_fraction;    /* of the Hertz collision time at the landing speed */
  double max_time;       /* s of simulated time */
  double freeze_depth;   /* diameters, 0: off */
  double settle_energy;  /* static when the kinetic energy per particle < this x m g d */
  double settle_force;   /* and the mean |F| / (m g) < this */
  uint64_t seed;
  int rates; /* >= 2: multi-rate steps of rates x the one-rate step, its fine sub-steps that one */
} pour_setup;

typedef struct pour_result {
  double phi_bulk; /* packing fraction of z in [3 d, surface - 3 d] */
  double surface;  /* m: mean column top */
  size_t n_bulk;   /* particles with centres in the slab */
  double time;     /* s simulated until static */
  long steps;
  double wall_seconds;
  int settled;
  double max_overlap_rel;
  size_t frozen; /* particles frozen at the end */
} pour_result;

void pour_defaults(pour_setup *s);
int pour_and_settle(const pour_setup *s, pour_result *out);

#endif
