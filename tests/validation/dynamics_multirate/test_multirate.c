/* Multi-rate steps (sd_dem_step_rates) against the laws a one-rate step
 * obeys, on scenes where the rows really split into fine and coarse ones:
 *
 *  1. Energy and momentum. A granular gas (125 spheres, periodic, no
 *     damping, no friction) with four grains at ~1 m/s among grains 500
 *     times slower, two sub-steps per step, 1e5 steps. The fine sub-step is
 *     t_c(2 v_max) / 400, as in validation_dynamics_energy, and a pair takes
 *     the coarse step only when its own need (t_c at its speed / 400) is at
 *     least 1.25 times that step: every pair is then resolved at least as
 *     finely as there, so the same bound holds, |dE| / E < 1e-6 (r-RESPA is
 *     symplectic while the classes stay; a class change, a force weighed
 *     wrongly or a missed slip would drift). Every kick is made of pair
 *     forces weighed alike on both rows, so the total momentum is conserved
 *     to rounding.
 *  2. Head-on Hertz-Tsuji collisions among slow spectators: the restitution
 *     within 0.002 of the target from 0.01 to 1 m/s, as
 *     validation_dynamics_collision asks of one rate at dt = t_c / 100: the
 *     colliding pair must be found fine before it touches (closing fast and
 *     soon) and stay fine while in contact.
 *  3. Pour and settle (1000 spheres, mu = 0.5, the packing test's bed) at
 *     twice the step of the packing test for the coarse rows: the bulk
 *     packing fraction in that test's published range [0.55, 0.62], and
 *     within 0.01 of the one-rate pour of the same grains (two sampling
 *     errors of ~500 bulk grains, ~0.005 each). */
#include "../dynamics_common/pour.h"
#include "sd_test.h"
#include <math.h>

static void energy_and_momentum(void) {
  const double r = 25e-6;
  const int side = 5;
  double a = 2.0 * r * pow(0.5236 / 0.35, 1.0 / 3.0);
  double lo[3] = {0, 0, 0}, hi[3] = {side * a, side * a, side * a};
  slsdem_boundary b[3] = {SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC,
                          SLSDEM_BOUNDARY_PERIODIC};
  dem_world w;
  world_init(&w, lo, hi, b, 0.0, SD_DEM_HERTZ, 0, 0, 0);
  w.mat[0].restitution = 1.0;
  CHECK(world_prepare(&w) == 0);
  double vmax;
  gas_fill(&w, r, side, a, 31, 1.0, 2e-3, &vmax); /* rows 0, 31, 62, 93: hot */
  size_t n = w.p.set.n;
  double ms = 0.5 * sd_dem_mass(&w.model, r, 0);
  double k = sd_dem_hertz_stiffness(w.model.coef[0].e_star, 0.5 * r);
  double t_c = sd_dem_hertz_contact_time(ms, k, 2.0 * vmax);
  double h = t_c / 400.0;
  w.rates = 2;
  w.rate_fraction = h / t_c; /* a pair at 2 v_max needs h */
  const double dt = 2.0 * h;
  double *v[3] = {world_real(&w, "velocity", 0), world_real(&w, "velocity", 1),
                  world_real(&w, "velocity", 2)};
  double e0 = 0.0, worst = 0.0, worst_p = 0.0;
  long contacts = 0;
  const long steps = 100000;
  for (long s = 0; s < steps; s++) {
    sd_dem_report rep;
    if (world_step(&w, dt, 1, &rep) != 0 || rep.nonfinite) {
      CHECK(0);
      break;
    }
    double e = rep.kinetic + rep.elastic;
    if (s == 0)
      e0 = e;
    worst = fmax(worst, fabs(e - e0) / e0);
    contacts += (long)rep.contacts; /* contact-steps: collisions happen */
    if (s % 100 == 0) {
      double p[3] = {0, 0, 0}, scale = 0.0;
      for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) {
          p[c] += v[c][i];
          scale += fabs(v[c][i]);
        }
      worst_p = fmax(worst_p, sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) / scale);
    }
  }
  double fine = (double)w.fine_row_steps / ((double)steps * (double)n);
  printf("energy: %zu particles, %ld steps of %.3e s (2 sub-steps of %.3e s for fine rows), "
         "fine rows %.1f %% of the row-steps, worst |dE|/E = %.3e, worst |P| / sum |m v| = "
         "%.2e, contact-steps %ld, neighbour builds %lld\n",
         n, steps, dt, h, 100.0 * fine, worst, worst_p, contacts, (long long)w.nb.builds);
  CHECK(worst < 1e-6);
  CHECK(worst_p < 1e-12);
  CHECK(fine > 0.0 && fine < 0.9); /* the rows really split */
  CHECK(contacts > 500);
  CHECK(w.nb.builds > 10); /* and the neighbour list was rebuilt under it */
  world_free(&w);
}

/* Two spheres of radius r closing at v along x, ten coarse steps apart, and
 * a row of slow spectators resting apart along y: the measured restitution. */
static double collide(double v, double e_target, int rates, double *fine_share) {
  const double r = 25e-6;
  dem_world w;
  double lo[3] = {-100 * r, -100 * r, -10 * r}, hi[3] = {100 * r, 100 * r, 10 * r};
  slsdem_boundary b[3] = {SLSDEM_BOUNDARY_OPEN, SLSDEM_BOUNDARY_OPEN, SLSDEM_BOUNDARY_OPEN};
  world_init(&w, lo, hi, b, 0.0, SD_DEM_HERTZ, 0, 0, 0);
  w.mat[0].restitution = e_target;
  world_prepare(&w);
  double ms = 0.5 * sd_dem_mass(&w.model, r, 0);
  double k = sd_dem_hertz_stiffness(w.model.coef[0].e_star, 0.5 * r);
  double t_c = sd_dem_hertz_contact_time(ms, k, v);
  double h = t_c / 100.0, dt = 2.0 * h; /* the collision at t_c / 100, as one rate there */
  w.rates = rates;
  w.rate_fraction = 0.01;
  if (rates < 2)
    dt = h; /* the one-rate reference at the fine step */
  double gap0 = 10.0 * dt * v;
  world_add(&w, -r - 0.5 * gap0, 0, 0, r, 0);
  world_add(&w, r + 0.5 * gap0, 0, 0, r, 0);
  for (int s = 0; s < 8; s++) /* spectators: pairs resting 0.1 r apart, creeping at 1e-5 m/s */
    world_add(&w, (-70.0 + 20.0 * s) * r, 40.0 * r + (s % 2) * 2.1 * r, 0, r, 0);
  double *vx = world_real(&w, "velocity", 0), *vy = world_real(&w, "velocity", 1);
  vx[0] = 0.5 * v;
  vx[1] = -0.5 * v;
  for (size_t i = 2; i < w.p.set.n; i++)
    vy[i] = (i % 2 ? -1.0 : 1.0) * 1e-5;
  long fine_rows = 0, steps = 0;
  for (long s = 0; s < 100000; s++) {
    sd_dem_report rep;
    if (world_step(&w, dt, 0, &rep) != 0) {
      CHECK(0);
      break;
    }
    steps++;
    fine_rows += (long)w.last_rates.n_fine;
    double *x = world_real(&w, "position", 0);
    if (x[1] - x[0] > 2.0 * r + gap0) /* apart again, and past the start */
      break;
  }
  vx = world_real(&w, "velocity", 0);
  double e = (vx[1] - vx[0]) / v; /* half-step velocities: no force acts apart */
  *fine_share = (double)fine_rows / ((double)steps * (double)w.p.set.n);
  world_free(&w);
  return e;
}

static void restitution(void) {
  const double speeds[] = {0.01, 0.1, 1.0};
  const double targets[] = {0.5, 0.9};
  for (int t = 0; t < 2; t++)
    for (int s = 0; s < 3; s++) {
      double fine, one_fine;
      double e = collide(speeds[s], targets[t], 2, &fine);
      double e1 = collide(speeds[s], targets[t], 1, &one_fine);
      printf("collision at %.2f m/s: restitution %.5f (target %.2f, error %+.1e; one rate at "
             "the fine step %.5f), fine rows %.1f %% of the row-steps\n",
             speeds[s], e, targets[t], e - targets[t], e1, 100.0 * fine);
      CHECK(fabs(e - targets[t]) < 0.002);
      CHECK(fine > 0.0 && fine < 0.5); /* the pair was fine, the spectators were not */
    }
}

static void packing(void) {
  pour_setup s;
  pour_result one, two;
  pour_defaults(&s);
  s.friction = 0.5;
  s.dt_fraction = 0.02; /* the packing test's step */
  CHECK(pour_and_settle(&s, &one) == 0);
  s.rates = 2;
  CHECK(pour_and_settle(&s, &two) == 0);
  printf("pour, mu = 0.5: one rate phi_bulk = %.4f (%ld steps, settled at %.3f s, %.1f s wall); "
         "two rates phi_bulk = %.4f (%ld steps, settled at %.3f s, %.1f s wall)\n",
         one.phi_bulk, one.steps, one.time, one.wall_seconds, two.phi_bulk, two.steps, two.time,
         two.wall_seconds);
  CHECK(one.settled && two.settled);
  CHECK(two.n_bulk > 300);
  CHECK(two.phi_bulk >= 0.55 && two.phi_bulk <= 0.62);
  CHECK(fabs(two.phi_bulk - one.phi_bulk) < 0.01);
}

int main(void) {
  energy_and_momentum();
  restitution();
  packing();
  return sd_test_finish("validation_dynamics_multirate");
}
