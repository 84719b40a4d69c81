/* A small stand-alone driver of the dynamics.dem kernel for validation
 * tests and benchmarks: the core's particle store and neighbour list around
 * sd_dem_step, without the module runtime. */
#ifndef DEM_HARNESS_H
#define DEM_HARNESS_H

#include "../../../modules/dynamics/dem/contact.h"
#include "../../../modules/dynamics/dem/dem_system.h"
#include "pairs.h"
#include "particles.h"

typedef struct dem_world {
  sd_particles p;
  sd_pairs pairs;
  sd_neighbour nb;
  slsdem_scene scene;
  sd_dem_model model;
  sd_dem_material mat[4];
  sd_dem_scratch scratch;
  int64_t steps, removed;
  /* 1: nothing outside world_step writes the particles between steps, so the
   * kernel may reuse the rows it prepared (sd_dem_arrays.continues) */
  int continuous;
  int no_pairs_version; /* 1: the kernel is not told when the pair list changes (slot path) */
  int rows_changed;     /* the last step removed particles */
  /* sd_dem_arrays.marks_version: made anew at a marking and after rows
   * changed (set rows_changed after writing frozen flags); no_marks_version
   * 1: the kernel is not told (reads the marks pair by pair) */
  uint64_t marks_version;
  int no_marks_version;
  /* 1: each step tells the neighbour list how far its rows moved at most
   * (sd_neighbour_moved), as dynamics.dem tells the clock; only when nothing
   * outside world_step moves the particles */
  int report_moves;
  /* 1: free flight (sd_dem_mark_coasting after each neighbour build) */
  int coast;
  double coast_reach; /* m, 0: marks last until the rebuild only */
  double coast_moved; /* m: largest travel since the marking (bound) */
  uint8_t *coast_rows;
  int64_t coast_builds; /* the build the marks belong to */
  size_t coast_cap;
  long long coasting_steps, coast_breaks; /* row-steps in free flight; premise failures */
  /* multi-rate steps (sd_dem_step_rates) when rates >= 2: the fine rows take
   * rates sub-steps of each step; the classes' thresholds follow
   * rate_fraction (the adaptive rule's dt_fraction). Not with removals: the
   * classes do not follow compacted rows. */
  int rates;
  double rate_fraction;
  int32_t *rate_classes;
  double *rate_motion[6];
  size_t rate_cap;
  sd_dem_rates last_rates;
  long long fine_row_steps; /* rows that took the fine sub-steps, summed over steps */
} dem_world;

/* Scene: box lo..hi with the given boundaries, gravity gz along z. */
void world_init(dem_world *w, const double lo[3], const double hi[3], const slsdem_boundary b[3],
                double gz, sd_dem_law law, int tangential, int rolling, int freeze);
/* Material 0 (and 1..3 by copying w->mat before world_prepare). */
int world_prepare(dem_world *w);
size_t world_add(dem_world *w, double x, double y, double z, double r, int32_t mat);
/* One step: neighbour check/rebuild, kernel step, removal of rows that left
 * through open sides. Returns 0 or an error. */
int world_step(dem_world *w, double dt, int energies, sd_dem_report *rep);
void world_free(dem_world *w);

/* Free-flight scenes (tests/validation/dynamics_coasting, bench_dynamics free): nx x nx x nz
 * grains of radius r on a lattice of spacing 2.6 r, jittered by up to r / 4 per axis (no
 * overlaps), in a periodic box with a floor and a lid one spacing above and two below the
 * cloud; a pour moves all at -0.5 m/s along z, a gas at random velocities of up to 1 m/s per
 * axis. World already initialised with its box from cloud_box. */
enum { CLOUD_POUR = 0, CLOUD_GAS = 1 };
void cloud_box(int nx, int nz, double r, double lo[3], double hi[3]);
void cloud_fill(dem_world *w, int nx, int nz, double r, int scene);

/* Granular gases (validation_dynamics_energy, _multirate): side^3 grains of radius r on a
 * lattice of spacing a, jittered by 0.2 of the gap, velocities uniform in +-speed/2 per axis
 * (speed hot for every hot_every-th row, 0: none, cold for the rest), net momentum removed;
 * the fastest grain's speed in *vmax. Draws from stream (42, 1). */
void gas_fill(dem_world *w, double r, int side, double a, int hot_every, double hot, double cold,
              double *vmax_out);

/* A colliding bed (validation_dynamics_threads, _simd): nx x nx x nz grains of radius r on a
 * simple-cubic lattice of spacing 1.995 r (0.25 % overlaps) resting on the floor of a box
 * periodic in x and y with a wall in z, 8 spacings higher than the bed, friction 0.5 on
 * material 0, velocities uniform in +-0.05 m/s per axis from stream (seed, 0). Initialises and
 * prepares w (gravity -9.81 m/s^2). */
void colliding_bed(dem_world *w, int nx, int nz, double r, sd_dem_law law, int tangential,
                   uint64_t seed);

double *world_real(dem_world *w, const char *name, int c);
/* Kernel views of the current store. */
void world_arrays(dem_world *w, sd_dem_arrays *a);

#endif
