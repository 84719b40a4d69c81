/* The contact kernel gives the same bits with every vector instruction set
 * it is built for (sd_dem_model.simd: baseline, AVX2, AVX-512; the module
 * parameter simd): each lane computes one contact with the same operations
 * in the same order, and no floating-point contraction is allowed (C11).
 * A disordered, colliding bed of 4608 grains, run 300 steps, with friction
 * and tangential history (the kernel with spins and springs) and without
 * (the kernel without either), with tensile forces clamped and not. The
 * instruction sets this CPU lacks are reported and left out: at least the
 * baseline and the widest this CPU has are compared. The finishing pass
 * also goes eight rows at a time with AVX-512 (finish8_avx512); a granular
 * gas over a floor, with grains in free flight and frozen grains, compares
 * it too. */
#include "../dynamics_common/dem_harness.h"
#include "sd_test.h"
#include <string.h>

static const char *simd_names[] = {"auto", "baseline", "avx2", "avx512"};

/* The world's position, velocity, spin and force (12 n values; spins zero
 * without friction), then the extra values tail[0..extra). */
static double *state_of(dem_world *w, const double *tail, int extra) {
  size_t n = w->p.set.n;
  const char *names[] = {"position", "velocity", "angular_velocity", "force"};
  double *state = malloc((12 * n + (size_t)extra) * sizeof *state);
  for (int f = 0; f < 4; f++)
    for (int c = 0; c < 3; c++) {
      const double *src = world_real(w, names[f], c);
      if (src)
        memcpy(state + (size_t)(3 * f + c) * n, src, n * sizeof(double));
      else
        memset(state + (size_t)(3 * f + c) * n, 0, n * sizeof(double));
    }
  memcpy(state + 12 * n, tail, (size_t)extra * sizeof *tail);
  return state;
}

static double *run(int simd, int tangential, int clamp, size_t *n_out, long long *contacts) {
  dem_world w;
  colliding_bed(&w, 24, 8, 25e-6, SD_DEM_HERTZ, tangential, 11);
  w.model.simd = simd;
  w.model.clamp = clamp;
  size_t n = w.p.set.n;
  sd_dem_arrays arr;
  world_arrays(&w, &arr);
  double dt = sd_dem_stable_dt(&w.model, &arr, 1.0, 0.01, 0.2);
  sd_dem_report rep;
  memset(&rep, 0, sizeof rep);
  for (int s = 0; s < 300; s++)
    if (world_step(&w, dt, 1, &rep) != 0) {
      CHECK(!"a step failed");
      break;
    }
  const double tail[2] = {rep.kinetic, rep.max_overlap_rel};
  double *state = state_of(&w, tail, 2);
  *n_out = n;
  *contacts = rep.contacts;
  world_free(&w);
  return state;
}

/* A granular gas landing on the floor, the finishing pass's other rows: grains in
 * free flight (marks after each rebuild), frozen grains (every 100 steps,
 * those that touch something and move slower than 1 m/s, whatever their
 * depth) and the energies taken at every step. The state after 600 steps,
 * its kinetic and potential energy and largest speed, the row-steps in free
 * flight and the frozen count. */
static double *run_landing(int simd, size_t *n_out, long long *coasting, size_t *frozen) {
  const double r = 25e-6;
  const int nx = 12, nz = 10;
  double lo[3], hi[3];
  cloud_box(nx, nz, r, lo, hi);
  slsdem_boundary b[3] = {SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_WALL};
  dem_world w;
  world_init(&w, lo, hi, b, -9.81, SD_DEM_HERTZ, 1, 0, 1);
  w.mat[0].friction = 0.5;
  world_prepare(&w);
  w.model.simd = simd;
  w.continuous = 1;
  w.coast = 1;
  cloud_fill(&w, nx, nz, r, CLOUD_GAS);
  size_t n = w.p.set.n;
  sd_dem_arrays arr;
  world_arrays(&w, &arr);
  double dt = sd_dem_stable_dt(&w.model, &arr, 1.0, 0.02, 0.2);
  sd_dem_report rep;
  memset(&rep, 0, sizeof rep);
  *frozen = 0;
  for (int s = 0; s < 600; s++) {
    if (world_step(&w, dt, 1, &rep) != 0) {
      CHECK(!"a step failed");
      break;
    }
    if (s % 100 == 99) {
      world_arrays(&w, &arr);
      *frozen = sd_dem_update_frozen(&w.model, &arr, -2 * r, 4 * r, 1.0, 1e6);
      w.rows_changed = 1; /* the kernel prepares its rows anew */
    }
  }
  const double tail[3] = {rep.kinetic, rep.gravity_pe, rep.max_speed};
  double *state = state_of(&w, tail, 3);
  *n_out = n;
  *coasting = w.coasting_steps;
  world_free(&w);
  return state;
}

static int compare_landing(void) {
  size_t n0, f0;
  long long c0;
  double *base = run_landing(SD_DEM_SIMD_BASELINE, &n0, &c0, &f0);
  CHECK(c0 > 0 && f0 > 0); /* the scene has both kinds of rows */
  int compared = 0;
  for (int simd = SD_DEM_SIMD_AUTO; simd <= SD_DEM_SIMD_AVX512; simd++) {
    if (simd == SD_DEM_SIMD_BASELINE || !sd_dem_simd_supported(simd))
      continue;
    size_t n, f;
    long long c;
    double *s = run_landing(simd, &n, &c, &f);
    CHECK(n == n0 && c == c0 && f == f0);
    size_t differ = 0;
    for (size_t k = 0; k < 12 * n0 + 3 && n == n0; k++)
      differ += memcmp(&s[k], &base[k], sizeof(double)) != 0;
    printf("gas on a floor: %s against baseline: %zu of %zu values differ (%lld row-steps in free "
           "flight, %zu frozen, potential energy %.17g J)\n",
           simd_names[simd], differ, 12 * n0 + 3, c, f, s[12 * n0 + 1]);
    CHECK(differ == 0);
    compared++;
    free(s);
  }
  free(base);
  return compared;
}

int main(void) {
  int compared = compare_landing();
  for (int tangential = 1; tangential >= 0; tangential--)
    for (int clamp = 1; clamp >= 0; clamp--) {
      size_t n0;
      long long c0;
      double *base = run(SD_DEM_SIMD_BASELINE, tangential, clamp, &n0, &c0);
      CHECK(c0 > 0);
      for (int simd = SD_DEM_SIMD_AUTO; simd <= SD_DEM_SIMD_AVX512; simd++) {
        if (simd == SD_DEM_SIMD_BASELINE)
          continue;
        if (!sd_dem_simd_supported(simd)) {
          printf("tangential %d, clamp %d: %s not on this CPU, left out\n", tangential, clamp,
                 simd_names[simd]);
          continue;
        }
        size_t n;
        long long c;
        double *s = run(simd, tangential, clamp, &n, &c);
        CHECK(n == n0 && c == c0);
        size_t differ = 0;
        for (size_t k = 0; k < 12 * n0 + 2 && n == n0; k++)
          differ += memcmp(&s[k], &base[k], sizeof(double)) != 0;
        printf("tangential %d, clamp %d: %s against baseline: %zu of %zu values differ (%lld "
               "contacts, kinetic energy %.17g J)\n",
               tangential, clamp, simd_names[simd], differ, 12 * n0 + 2, c, s[12 * n0]);
        CHECK(differ == 0);
        compared++;
        free(s);
      }
      free(base);
    }
  /* auto at least, on any CPU: once for the landing, four times for the bed */
  CHECK(compared >= 5);
  return sd_test_finish("validation_dynamics_simd");
}
