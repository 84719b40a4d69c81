/* The step proposal's closing pairs, by speed (sd_dem_stats.closing_t).
 *
 * The adaptive rule asks of every pair or wall a grain closes on that either
 * its gap does not close within the step or the step resolves the impact at
 * its closing speed. Taking the largest closing speed and the shortest time
 * to contact of the whole step together binds the step by a pair that does
 * not exist when the two belong to different grains; on the thesis bed
 * ringing down, a grain falling at 1.2 cm/s 30 um above the floor and a slow
 * pair almost touching held the step at the impact time of 1.2 cm/s. The
 * kernel now keeps the shortest time per speed bin.
 *
 * Scene: a pair A closing at 1 mm/s across a gap of 1e-7 r, and a grain B
 * falling at 1 m/s 30 r above the floor, no gravity. After one step:
 *  - A's time to contact lies in a bin whose top speed is at least A's
 *    closing speed and at most 4 times it (a bin spans a factor 2, and the
 *    bin is found from exponents, at most one above), B's likewise;
 *  - the largest speed and the shortest time are those of B and A;
 *  - the rule over the bins is never below the rule over the largest speed
 *    and the shortest time, and here exceeds it by at least
 *    (1 m/s / 4 mm/s)^(1/5) = 3.0, the impact times' ratio.
 *
 * The horizon (sd_dem_model.growth_cap): with the module's cap of 1.2 on the
 * step's growth, a pair or wall whose time to contact is at least
 * (1 + 2 * 1.2) dt is left out of the bins, as its bound cannot bind. For
 * steps of 1e-12 to 1e-5 s (A and B inside and beyond the horizon), against
 * the same scene without a cap: the bins inside the horizon are the same
 * bits, those beyond it no shorter, the largest speed the same, and the rule
 * capped at 1.2 dt the same bits; and at least one time was left out. */
#include "../dynamics_common/dem_harness.h"
#include "sd_test.h"
#include <math.h>
#include <string.h>

static const double r = 25e-6;
static const double gap_a = 1e-7 * 25e-6, v_a = 1e-3, gap_b = 30.0 * 25e-6, v_b = 1.0;

/* The scene, with the kernel told of a growth cap (0: none). */
static void scene(dem_world *w, double growth_cap) {
  double lo[3] = {0, 0, 0}, hi[3] = {40 * r, 40 * r, 80 * r};
  slsdem_boundary b[3] = {SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_WALL};
  world_init(w, lo, hi, b, 0.0, SD_DEM_HERTZ, 0, 0, 0);
  w->model.growth_cap = growth_cap;
  CHECK(world_prepare(w) == 0);
  world_add(w, 10 * r, 10 * r, 40 * r, r, 0);
  world_add(w, 12 * r + gap_a, 10 * r, 40 * r, r, 0);
  world_add(w, 30 * r, 30 * r, r + gap_b, r, 0);
  double *vx = world_real(w, "velocity", 0), *vz = world_real(w, "velocity", 2);
  vx[0] = 0.5 * v_a;
  vx[1] = -0.5 * v_a;
  vz[2] = -v_b;
}

/* The rule over the bins as dynamics.dem applies it (step 0.05 t_c, the
 * last step's length subtracted from the times). */
static double bins_rule(const dem_world *w, const sd_dem_report *rep, double last) {
  const double *bins = w->scratch.closing_t;
  double rmin[1] = {r}, dt = INFINITY;
  for (int k = 0; k < SD_DEM_CLOSING_BINS; k++)
    if (bins[k] < INFINITY)
      dt = fmin(dt,
                sd_dem_closing_dt(&w->model, rmin, bins[k] - last,
                                  sd_dem_closing_bin_top(k, rep->approach_speed), 0.05, INFINITY));
  return dt;
}

static void horizon_check(void) {
  const double cap = 1.2, steps[5] = {1e-12, 1e-10, 2e-9, 1e-7, 1e-5};
  int left_out = 0;
  for (int s = 0; s < 5; s++) {
    const double dt = steps[s], horizon = (1.0 + 2.0 * cap) * dt;
    dem_world w0, w1;
    sd_dem_report rep0, rep1;
    scene(&w0, 0.0);
    scene(&w1, cap);
    CHECK(world_step(&w0, dt, 0, &rep0) == 0);
    CHECK(world_step(&w1, dt, 0, &rep1) == 0);
    const double *b0 = w0.scratch.closing_t, *b1 = w1.scratch.closing_t;
    for (int k = 0; k < SD_DEM_CLOSING_BINS; k++) {
      if (b0[k] < horizon)
        CHECK(memcmp(&b0[k], &b1[k], sizeof b0[k]) == 0);
      else
        CHECK(b1[k] >= b0[k]);
      left_out += b0[k] < INFINITY && b1[k] == INFINITY;
    }
    CHECK(memcmp(&rep0.approach_speed, &rep1.approach_speed, sizeof rep0.approach_speed) == 0);
    double rule0 = fmin(bins_rule(&w0, &rep0, dt), cap * dt);
    double rule1 = fmin(bins_rule(&w1, &rep1, dt), cap * dt);
    printf("horizon: step %.0e s, rule capped at 1.2 dt %.6e s without the horizon, %.6e s with "
           "it\n",
           dt, rule0, rule1);
    CHECK(memcmp(&rule0, &rule1, sizeof rule0) == 0);
    world_free(&w0);
    world_free(&w1);
  }
  printf("horizon: %d bin times left out over the five steps\n", left_out);
  CHECK(left_out > 0);
}

int main(void) {
  dem_world w;
  scene(&w, 0.0);
  sd_dem_report rep;
  CHECK(world_step(&w, 1e-12, 0, &rep) == 0);
  const double *bins = w.scratch.closing_t;
  const double t_a = gap_a / v_a, t_b = gap_b / v_b;
  int k_a = -1, k_b = -1;
  for (int k = 0; k < SD_DEM_CLOSING_BINS; k++) {
    /* A's gap, 1e-7 r, is the difference of two positions of ~12 r: known to ~2e-8 */
    if (fabs(bins[k] - t_a) <= 1e-6 * t_a)
      k_a = k;
    if (fabs(bins[k] - t_b) <= 1e-9 * t_b)
      k_b = k;
  }
  printf("closing bins: A (%.0e m/s, t = %.3e s) in bin %d (top %.3e m/s), B (%.0e m/s, t = "
         "%.3e s) in bin %d (top %.3e m/s); largest speed %.3e m/s, shortest time %.3e s\n",
         v_a, t_a, k_a, k_a >= 0 ? sd_dem_closing_bin_top(k_a, rep.approach_speed) : NAN, v_b, t_b,
         k_b, k_b >= 0 ? sd_dem_closing_bin_top(k_b, rep.approach_speed) : NAN, rep.approach_speed,
         rep.approach_time);
  CHECK(k_a >= 0 && k_b >= 0 && k_a != k_b);
  if (k_a >= 0 && k_b >= 0) {
    double top_a = sd_dem_closing_bin_top(k_a, rep.approach_speed);
    double top_b = sd_dem_closing_bin_top(k_b, rep.approach_speed);
    CHECK(top_a >= v_a && top_a <= 4.0 * v_a);
    CHECK(top_b >= v_b && top_b <= 4.0 * v_b);
    CHECK(fabs(rep.approach_speed - v_b) <= 1e-12 * v_b);
    CHECK(fabs(rep.approach_time - t_a) <= 1e-6 * t_a);
    /* the rule as dynamics.dem applies it (step 0.05 t_c, the last step's
     * length subtracted from the times) */
    double rmin[1] = {r};
    const double fc = 0.05, last = 1e-12;
    double mixed = sd_dem_closing_dt(&w.model, rmin, rep.approach_time - last, rep.approach_speed,
                                     fc, INFINITY);
    double by_bins = INFINITY;
    for (int k = 0; k < SD_DEM_CLOSING_BINS; k++)
      if (bins[k] < INFINITY)
        by_bins = fmin(by_bins, sd_dem_closing_dt(&w.model, rmin, bins[k] - last,
                                                  sd_dem_closing_bin_top(k, rep.approach_speed), fc,
                                                  INFINITY));
    printf("step bound: %.3e s from the largest speed and shortest time, %.3e s from the bins "
           "(%.2f times)\n",
           mixed, by_bins, by_bins / mixed);
    CHECK(by_bins >= mixed);
    CHECK(by_bins >= pow(v_b / (4.0 * v_a), 0.2) * mixed * (1.0 - 1e-9));
  }
  world_free(&w);
  horizon_check();
  return sd_test_finish("validation_dynamics_closing");
}
