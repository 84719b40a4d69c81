/* Step census of dynamics.dem: the step each moving grain would need on its
 * own, by the bounds of the adaptive rule applied to that grain's contacts,
 * closing pairs, walls and travel alone. One global step is the smallest of
 * these needs; an integrator that stepped each grain at its own need (a
 * multi-rate, or block time step, scheme) could at best save the ratio of
 * the grain-steps of the two. The census measures that ceiling; it changes
 * nothing in the run. */
#ifndef SD_DEM_STEP_CENSUS_H
#define SD_DEM_STEP_CENSUS_H

#include "dem_system.h"

/* Levels of a block scheme: grain i steps dt 2^k_i, k_i <= this. */
#define SD_DEM_CENSUS_LEVELS 20

/* Sums of one or more censuses (add samples by calling again: nothing is reset). */
typedef struct sd_dem_census {
  double moving; /* grains integrated (not frozen) */
  double blocks; /* sum of 2^-k_i, k_i the largest level (<= SD_DEM_CENSUS_LEVELS) with
                    dt 2^k_i <= need_i: the grain-steps of a block scheme, per global step */
  double ideal;  /* sum of min(1, dt / need_i): per-grain steps of exactly their need */
  double level0; /* grains with need_i < 2 dt: the global step binds them */
  /* the same two sums over the grains not in free flight (a->coast), which
   * pay the full pass: what a block scheme could save of that cost */
  double moving_full, blocks_full;
  /* grains whose own need is set by: a contact, a closing pair or wall, their
   * travel (reach / |v|), the fall from rest (sqrt(2 reach / |g|)); none
   * (at rest, no gravity, nothing near: need infinite, top level) */
  double by_contact, by_closing, by_travel, by_fall, unbound;
  double samples;
} sd_dem_census;

/* Adds the census of the present state to *c. dt: the step just taken (the
 * global one); reach: the largest travel per step (the rule's displacement x
 * the smallest radius); rmin, fraction_collision, fraction_rayleigh as for
 * sd_dem_stable_dt_for. Velocities are those the arrays hold (half step).
 * Per grain i the need is the smallest of:
 *   - for each contact (pair or wall): fraction_collision t_c(v_c), v_c =
 *     sqrt(v_n^2 + 2 E_n / m*), the impact speed the contact's energy stands for;
 *   - for each closing pair or wall not in contact, gap g, closing speed v_a:
 *     max(g / (2 v_a), fraction_collision t_c(v_a));
 *   - reach / |v_i|, and sqrt(2 reach / |g|) under gravity.
 * A pair binds both grains (a frozen one has no need). The blade is not
 * looked at. Returns 0 or SLSDEM_ERR_NOMEM (nothing added then). */
int sd_dem_step_census(const sd_dem_model *m, const sd_dem_arrays *a, const double *rmin,
                       double fraction_collision, double fraction_rayleigh, double reach, double dt,
                       sd_dem_census *c);

#endif
