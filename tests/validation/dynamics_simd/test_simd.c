/* The contact kernel gives the same bits with every vector instruction set
 * it is built for (sd_dem_model.simd: baseline, AVX2, AVX-512; the module
 * parameter simd): each lane computes one contact with the same operations
 * in the same order, and no floating-point contraction is allowed (C11).
 * A disordered, colliding bed of 4608 grains, run 300 steps, with friction
 * and tangential history (the kernel with spins and springs) and without
 * (the kernel without either), with tensile forces clamped and not. The
 * instruction sets this CPU lacks are reported and left out: at least the
 * baseline and the widest this CPU has are compared. */
#include "../dynamics_common/dem_harness.h"
#include "sd_test.h"
#include <string.h>

static const char *simd_names[] = {"auto", "baseline", "avx2", "avx512"};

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
  const char *names[] = {"position", "velocity", "angular_velocity", "force"};
  double *state = malloc((12 * n + 2) * sizeof *state);
  for (int f = 0; f < 4; f++)
    for (int c = 0; c < 3; c++) {
      const double *src = world_real(&w, names[f], c); /* no spins without friction */
      if (src)
        memcpy(state + (size_t)(3 * f + c) * n, src, n * sizeof(double));
      else
        memset(state + (size_t)(3 * f + c) * n, 0, n * sizeof(double));
    }
  state[12 * n] = rep.kinetic;
  state[12 * n + 1] = rep.max_overlap_rel;
  *n_out = n;
  *contacts = rep.contacts;
  world_free(&w);
  return state;
}

int main(void) {
  int compared = 0;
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
  /* auto at least, on any CPU */
  CHECK(compared >= 4);
  return sd_test_finish("validation_dynamics_simd");
}
