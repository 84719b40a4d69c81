/* Free flight (sd_dem_mark_coasting): rows that cannot touch anything before
 * the next neighbour rebuild move in a lean pass and skip the contact loop.
 * It must change nothing but the cost:
 *  - a pour (a cloud falling at one speed onto a floor, the bottom layers
 *    landing) and a granular gas (random velocities, collisions in the air),
 *    with friction, history and rotation, Hertz and linear, give the same bits
 *    with and without coasting, with one thread and with two;
 *  - a grain that flew free the whole run sits where the exact ballistic
 *    solution puts it (velocity Verlet is exact under constant gravity, so
 *    only rounding remains: 1e-14 m is 50 times the bound n eps |z| for the
 *    steps run here);
 *  - the premise never failed (no coasting row met a wall), and a real share
 *    of the row-steps was taken in free flight (else the test shows nothing). */
#include "../dynamics_common/dem_harness.h"
#include "sd_test.h"
#include <math.h>
#include <slsdem/random.h>
#include <stdlib.h>
#include <string.h>

typedef struct outcome {
  size_t n;
  double *state;            /* position, velocity, angular velocity, force: 12 n */
  long long coasting_steps; /* row-steps in free flight */
  long long row_steps;      /* all row-steps */
  long long breaks;
  double worst_ballistic; /* m: largest |z - exact| of grains that never touched */
  size_t ballistic_grains;
} outcome;

enum { POUR = CLOUD_POUR, GAS = CLOUD_GAS };

static void run(int scene, sd_dem_law law, int coast, double reach, int threads, int nx, int nz,
                int steps, outcome *out) {
  const double r = 25e-6;
  double lo[3], hi[3];
  cloud_box(nx, nz, r, lo, hi);
  slsdem_boundary b[3] = {SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_WALL};
  dem_world w;
  world_init(&w, lo, hi, b, -9.81, law, 1, 0, 0);
  w.mat[0].friction = 0.5;
  w.model.linear_c = 1e-5; /* under-damped (restitution ~0.9): the step follows the spring */
  world_prepare(&w);
  w.model.threads = threads;
  w.continuous = 1;
  w.coast = coast;
  cloud_fill(&w, nx, nz, r, scene);
  size_t n = w.p.set.n;
  w.coast_reach = reach * w.nb.skin;
  double *v[3] = {world_real(&w, "velocity", 0), world_real(&w, "velocity", 1),
                  world_real(&w, "velocity", 2)};
  double *z = world_real(&w, "position", 2);
  double *z0 = malloc(n * sizeof *z0), *vz0 = malloc(n * sizeof *vz0);
  int *touched = calloc(n, sizeof *touched);
  memcpy(z0, z, n * sizeof *z0);
  memcpy(vz0, v[2], n * sizeof *vz0);
  sd_dem_arrays arr;
  world_arrays(&w, &arr);
  const double dt = sd_dem_stable_dt(&w.model, &arr, 1.0, 0.02, 0.2);
  sd_dem_report rep;
  long long row_steps = 0;
  for (int s = 0; s < steps; s++) {
    if (world_step(&w, dt, 0, &rep) != 0)
      break;
    row_steps += (long long)n;
    /* the grains that have felt a force other than gravity */
    double *fz = world_real(&w, "force", 2), *fx = world_real(&w, "force", 0);
    for (size_t i = 0; i < n; i++) {
      double m = sd_dem_mass(&w.model, r, 0);
      if (fabs(fz[i] - m * -9.81) > 1e-12 * m * 9.81 || fx[i] != 0.0)
        touched[i] = 1;
    }
  }
  /* exact free flight: z = z0 + vz0 t + g t^2 / 2 (no particle left, rows unchanged) */
  double t = steps * dt, worst = 0.0;
  size_t free_grains = 0;
  for (size_t i = 0; i < n; i++)
    if (!touched[i]) {
      worst = fmax(worst, fabs(z[i] - (z0[i] + vz0[i] * t - 0.5 * 9.81 * t * t)));
      free_grains++;
    }
  const char *names[] = {"position", "velocity", "angular_velocity", "force"};
  out->state = malloc(12 * n * sizeof *out->state);
  for (int f = 0; f < 4; f++)
    for (int c = 0; c < 3; c++)
      memcpy(out->state + (size_t)(3 * f + c) * n, world_real(&w, names[f], c), n * sizeof(double));
  out->n = n;
  out->coasting_steps = w.coasting_steps;
  out->row_steps = row_steps;
  out->breaks = w.coast_breaks;
  out->worst_ballistic = worst;
  out->ballistic_grains = free_grains;
  printf("%s, law %d, coasting %s (reach %.2f skin), %d thread(s): %zu grains, %d steps of %.3g s, "
         "%lld "
         "neighbour builds, %lld contacts at the end, %.1f %% of the row-steps in free flight, "
         "%zu grains never touched (worst |z - exact| %.3g m)\n",
         scene == POUR ? "pour" : "gas", (int)law, coast ? "on" : "off", reach, threads, n, steps,
         dt, (long long)w.nb.builds, rep.contacts,
         100.0 * (double)w.coasting_steps / (double)row_steps, free_grains, worst);
  free(z0);
  free(vz0);
  free(touched);
  world_free(&w);
}

static size_t differences(const outcome *a, const outcome *b) {
  if (a->n != b->n)
    return (size_t)-1;
  size_t d = 0;
  for (size_t k = 0; k < 12 * a->n; k++)
    d += memcmp(&a->state[k], &b->state[k], sizeof(double)) != 0;
  return d;
}

int main(void) {
  struct {
    int scene;
    sd_dem_law law;
    int nx, nz, steps, threads;
  } cases[] = {
      {POUR, SD_DEM_HERTZ, 24, 16, 2000, 2}, /* 9216 grains: the threaded loops run */
      {GAS, SD_DEM_HERTZ, 14, 14, 3000, 1},
      {GAS, SD_DEM_LINEAR, 14, 14, 3000, 1},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    outcome off;
    run(cases[c].scene, cases[c].law, 0, 0.0, 1, cases[c].nx, cases[c].nz, cases[c].steps, &off);
    /* marks until the rebuild only, and with a reach (the module's default) */
    const double reaches[] = {0.0, 0.25};
    double share[2];
    for (int k = 0; k < 2; k++) {
      outcome on;
      run(cases[c].scene, cases[c].law, 1, reaches[k], 1, cases[c].nx, cases[c].nz, cases[c].steps,
          &on);
      size_t d = differences(&off, &on);
      printf("  %zu of %zu state values differ with and without coasting\n", d, 12 * off.n);
      CHECK(d == 0);
      CHECK(on.breaks == 0);
      CHECK(on.ballistic_grains > 0);
      CHECK(on.worst_ballistic <= 1e-14);
      share[k] = (double)on.coasting_steps / (double)on.row_steps;
      free(on.state);
    }
    /* a pour flies free mostly, a gas less; both must coast for the test to mean anything,
     * and a reach can only add grains */
    CHECK(share[0] > (cases[c].scene == POUR ? 0.5 : 0.05));
    CHECK(share[1] >= share[0]);
    if (cases[c].threads > 1) {
      outcome on2;
      run(cases[c].scene, cases[c].law, 1, 0.25, cases[c].threads, cases[c].nx, cases[c].nz,
          cases[c].steps, &on2);
      size_t d2 = differences(&off, &on2);
      printf("  %zu of %zu state values differ between one thread without coasting and two "
             "with\n",
             d2, 12 * off.n);
      CHECK(d2 == 0);
      free(on2.state);
    }
    free(off.state);
  }
  return sd_test_finish("validation_dynamics_coasting");
}
