/* bench_radiation: figures for docs/performance-radiation.md.
 *
 *   bench_radiation [repeats]
 *
 * 1. Slab rate: packets per second for the MCML reference slab (albedo 0.9,
 *    g = 0.75, tau = 2, n = 1), 1 and 2 threads; median of repeats, both per
 *    wall second and per CPU second (the per-core figure, robust against other
 *    load on the machine).
 * 2. Error against cost: packets vs |R - 0.09739|, |T - 0.66096| (van de
 *    Hulst, as in the MCML manual), the standard errors and the seconds.
 * 3. Bed mode: the IV-1.2 scene (200 x 200 x 100 um, 10 um grains, w = 50.8 um):
 *    Monte Carlo packets per second, Beer-Lambert and surface cost per step,
 *    and the cost of rebuilding the height map and ownership grid.
 * 0. The inline free-path log and azimuth cosine of the transport kernel
 *    against libm: largest deviation over 1e8 variates drawn as the kernel
 *    draws them (the bias argument is in rad_optics.h).
 *
 * `bench_radiation repeats slab` prints sections 0 and 1 only.
 *
 * 4. The IV-1.2 comparison in numbers (Fig. IV-1.12): absorbed power density
 *    normalised by q0 = (1 - R_e) alpha I0 at optic radius tau_r = alpha r of 0
 *    and 0.4, along optical depth, for Beer-Lambert (exact) and Monte Carlo
 *    without and with scattering, in a 200 x 200 x 100 um medium. */
#include "fake_host.h"
#include "rad_bed.h"
#include "rad_deterministic.h"
#include "rad_kernel.h"
#include "rad_mc.h"
#include "rad_optics.h"

#include <slsdem/random.h>

#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include "../common/bench_median.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(clockid_t c) {
  struct timespec t;
  clock_gettime(c, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void reference_medium(rad_medium *m, int threads) {
  rad_medium_defaults(m);
  m->albedo = 0.9;
  m->anisotropy = 0.75;
  m->threads = threads;
}

/* Section 4: a laterally periodic layer whose "owners" are the bins of an
 * (r, depth) histogram around the beam centre. */
typedef struct rz_hist {
  double cx, cy, dr, dd;
  int nr, nd;
} rz_hist;

static double slab_thickness(const void *u, double x, double y) {
  (void)u;
  (void)x;
  (void)y;
  return 100e-6;
}

static int64_t rz_owner(const void *u, double x, double y, double d) {
  const rz_hist *h = u;
  int ir = (int)(hypot(x - h->cx, y - h->cy) / h->dr), id = (int)(d / h->dd);
  if (ir >= h->nr)
    ir = h->nr; /* overflow bin */
  if (id >= h->nd)
    id = h->nd - 1;
  return (int64_t)id * (h->nr + 1) + ir;
}

static void fig_iv_1_12(void) {
  const double alpha = 20000.0, w = 50.8e-6, Re = 0.04;
  rz_hist h = {100e-6, 100e-6, 2.5e-6, 6.25e-6, 40, 16};
  size_t nb = (size_t)h.nd * (h.nr + 1);
  rad_geometry geo = {{0, 0}, {200e-6, 200e-6}, {1, 1}, slab_thickness, rz_owner, &h};
  rad_beam_spot spot = {100e-6, 100e-6, w};
  double *mc0 = calloc(nb, sizeof(double)), *mc9 = calloc(nb, sizeof(double));
  for (int v = 0; v < 2; v++) {
    rad_medium m;
    rad_medium_defaults(&m);
    m.extinction = alpha;
    m.albedo = v == 0 ? 0.0 : 0.9;
    m.anisotropy = 0.9;
    m.entry_reflectance = Re;
    m.substrate = RAD_SUBSTRATE_ABSORB;
    rad_tally t;
    rad_mc_beam(&m, &geo, &spot, 4000000, 7, 1, v == 0 ? mc0 : mc9, nb, &t);
  }
  /* q / q0 in a bin = (deposited fraction of P) / (bin volume) / ((1-Re) alpha I0 / P) */
  const double I0P = 2.0 / (M_PI * w * w);
  printf("\n# 4. IV-1.2 (Fig. IV-1.12) in numbers: q/q0 along optical depth at optic radius "
         "tau_r = alpha r (4e6 packets; w = 50.8 um, alpha = 20000 1/m, g = 0.9)\n");
  printf("tau_z   BL(tau_r=0) MC_w0(0)  MC_w0.9(0) | BL(tau_r=0.4) MC_w0(0.4) MC_w0.9(0.4)\n");
  const int irs[2] = {0, 8}; /* r in [0, 2.5) um and [20, 22.5) um: tau_r 0.025 and 0.425 */
  for (int id = 0; id < h.nd; id++) {
    double z0 = id * h.dd, z1 = z0 + h.dd;
    printf("%5.3f ", alpha * 0.5 * (z0 + z1));
    for (int k = 0; k < 2; k++) {
      int ir = irs[k];
      double r0 = ir * h.dr, r1 = r0 + h.dr;
      double vol = M_PI * (r1 * r1 - r0 * r0) * h.dd;
      /* exact bin average of the Beer-Lambert density */
      double lat = exp(-2 * r0 * r0 / (w * w)) - exp(-2 * r1 * r1 / (w * w)); /* fraction of P */
      double bl = (1 - Re) * lat * (exp(-alpha * z0) - exp(-alpha * z1)) / vol;
      double norm = (1 - Re) * alpha * I0P;
      size_t b = (size_t)id * (h.nr + 1) + ir;
      printf(" %10.4f %10.4f %10.4f %s", bl / norm, mc0[b] / vol / norm, mc9[b] / vol / norm,
             k == 0 ? "|" : "");
    }
    printf("\n");
  }
  free(mc0);
  free(mc9);
}

static void fast_math_check(void) {
  slsdem_rng r;
  slsdem_rng_init(&r, 1, 2, 3);
  double log_ulp = 0.0, cos_abs = 0.0;
  for (long i = 0; i < 100000000; i++) {
    double u = slsdem_rng_u01(&r), ref = -log(u);
    double e = fabs(rad_neg_log_u01(u) - ref) / (ref * 2.220446049250313e-16);
    if (e > log_ulp)
      log_ulp = e;
    uint64_t q = slsdem_rng_u64(&r);
    double xi = ((double)(q >> 32) + 0.5) * (1.0 / 4294967296.0);
    double d = fabs(rad_cos_2pi(xi) - cos(2.0 * M_PI * xi));
    if (d > cos_abs)
      cos_abs = d;
  }
  printf("# 0. inline transcendentals against libm, 1e8 variates each\n");
  printf("-log(u): largest deviation %.2f ulp (relative); cos(2 pi xi): largest deviation "
         "%.2e (absolute)\n",
         log_ulp, cos_abs);
  /* the SIMD and the portable slab kernel give every packet the same draws
   * and operations: results agree to rounding (sums in another order) */
  int simd = rad_mc_simd_active();
  rad_slab_result a, b;
  rad_medium m;
  reference_medium(&m, 1);
  /* the portable run first: after AVX-512 code, scalar code in the same
   * process was measured about 20 % slower (docs/performance-radiation.md) */
  rad_mc_set_simd(0);
  double c0 = now(CLOCK_PROCESS_CPUTIME_ID);
  rad_mc_slab(&m, 2.0, 1000000, 3, 0, 10, &b);
  double portable = 1.0 / (now(CLOCK_PROCESS_CPUTIME_ID) - c0);
  rad_mc_set_simd(1);
  rad_mc_slab(&m, 2.0, 1000000, 3, 0, 10, &a);
  double dev = 0.0;
  for (int i = 0; i < RAD_NTERMS; i++)
    dev = fmax(dev, fabs(rad_tally_mean(&a.tally, i) - rad_tally_mean(&b.tally, i)));
  for (int j = 0; j < 10; j++)
    dev = fmax(dev, fabs(a.absorbed[j] - b.absorbed[j]));
  printf("slab kernel: SIMD (AVX-512) %s; SIMD vs portable, largest difference of a ledger "
         "term or depth bin %.1e (1e6 packets); portable version %.2f M packets per CPU "
         "second (once)\n\n",
         simd ? "in use" : "not available", dev, portable);
  rad_slab_result_free(&a);
  rad_slab_result_free(&b);
}

int main(int argc, char **argv) {
  int reps = argc > 1 ? atoi(argv[1]) : 5;
  if (reps < 1)
    reps = 1;
  int slab_only = argc > 2 && strcmp(argv[2], "slab") == 0;
  fast_math_check();
  printf("# 1. slab a=0.9 g=0.75 tau=2 n=1, 2e6 packets, median of %d\n", reps);
  printf("threads  Mpackets/s(wall)  Mpackets/s(per CPU second)\n");
  for (int th = 1; th <= 2; th++) {
    double w[64], c[64];
    for (int k = 0; k < reps && k < 64; k++) {
      rad_medium m;
      reference_medium(&m, th);
      rad_slab_result r;
      double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
      rad_mc_slab(&m, 2.0, 2000000, (uint64_t)k + 1, 0, 10, &r);
      double w1 = now(CLOCK_MONOTONIC), c1 = now(CLOCK_PROCESS_CPUTIME_ID);
      w[k] = 2.0 / (w1 - w0);
      c[k] = 2.0 / (c1 - c0);
      rad_slab_result_free(&r);
    }
    printf("%7d  %16.2f  %26.2f\n", th, bench_median(w, reps), bench_median(c, reps));
  }
  if (slab_only)
    return 0;

  printf("\n# 2. error against cost (1 thread), reference R 0.09739 T 0.66096; seconds: median "
         "of %d\n",
         reps);
  printf("packets    R         |R-ref|   se(R)     T         |T-ref|   se(T)     seconds\n");
  for (int64_t n = 10000; n <= 10000000; n *= 10) {
    for (int f = 1; f <= 3; f += 2) {
      int64_t N = n * f;
      if (N > 10000000)
        break;
      double sec[64];
      rad_slab_result keep;
      memset(&keep, 0, sizeof keep);
      for (int k = 0; k < reps && k < 64; k++) {
        rad_medium m;
        reference_medium(&m, 1);
        rad_slab_result r;
        double c0 = now(CLOCK_PROCESS_CPUTIME_ID);
        rad_mc_slab(&m, 2.0, N, 1, 0, 10, &r);
        sec[k] = now(CLOCK_PROCESS_CPUTIME_ID) - c0;
        if (k == 0)
          keep = r;
        else
          rad_slab_result_free(&r);
      }
      double R = rad_tally_mean(&keep.tally, RAD_T_DIFFUSE),
             T = rad_tally_mean(&keep.tally, RAD_T_TRANSMITTED);
      printf("%-9lld  %.5f  %.2e  %.2e  %.5f  %.2e  %.2e  %.4f\n", (long long)N, R,
             fabs(R - 0.09739), rad_tally_se(&keep.tally, RAD_T_DIFFUSE), T, fabs(T - 0.66096),
             rad_tally_se(&keep.tally, RAD_T_TRANSMITTED), bench_median(sec, reps));
      rad_slab_result_free(&keep);
    }
  }

  printf("\n# 3. bed mode, IV-1.2 scene: jittered lattice of 10 um grains in 200x200x100 um, "
         "periodic sides, w = 50.8 um, alpha = 20000 1/m, albedo 0.9, g = 0.9\n");
  double *x, *y, *z, *r;
  const double lo[3] = {0, 0, 0}, hi[3] = {200e-6, 200e-6, 100e-6};
  int64_t n = fake_bed(5e-6, lo, hi, 3, &x, &y, &z, &r);
  const double lo2[2] = {0, 0}, hi2[2] = {200e-6, 200e-6};
  const int per[2] = {1, 1};
  double tb[64];
  rad_bed bed;
  memset(&bed, 0, sizeof bed);
  for (int k = 0; k < reps && k < 64; k++) {
    rad_bed_free(&bed);
    double w0 = now(CLOCK_MONOTONIC);
    rad_bed_build(&bed, n, x, y, z, r, lo2, hi2, per, 2.5e-6, 1);
    tb[k] = now(CLOCK_MONOTONIC) - w0;
  }
  printf("particles %lld, voxels %d x %d x %d; grid build (1 thread) %.1f ms\n", (long long)n,
         bed.nx, bed.ny, bed.nz, 1e3 * bench_median(tb, reps));
  double *dep = calloc((size_t)n, sizeof(double));
  rad_beam_spot spot = {100e-6, 100e-6, 50.8e-6};
  double ta[64], tl[64];
  for (int k = 0; k < reps && k < 64; k++) {
    rad_det_ledger l;
    double w0 = now(CLOCK_MONOTONIC);
    rad_surface_deposit(&bed, &spot, 0.04, dep, &l);
    double w1 = now(CLOCK_MONOTONIC);
    rad_beer_lambert_deposit(&bed, &spot, 0.04, 20000.0, dep, &l);
    double w2 = now(CLOCK_MONOTONIC);
    ta[k] = w1 - w0;
    tl[k] = w2 - w1;
  }
  printf("surface_gaussian per step %.3f ms, beer_lambert per step %.3f ms (grid cached)\n",
         1e3 * bench_median(ta, reps), 1e3 * bench_median(tl, reps));
  rad_geometry geo = {{0, 0}, {200e-6, 200e-6}, {1, 1}, rad_bed_thickness, rad_bed_owner, &bed};
  printf("threads  Mpackets/s(wall)  Mpackets/s(per CPU second)  (1e6 packets)\n");
  for (int th = 1; th <= 2; th++) {
    double w[64], c[64];
    for (int k = 0; k < reps && k < 64; k++) {
      rad_medium m;
      rad_medium_defaults(&m);
      m.extinction = 20000.0;
      m.albedo = 0.9;
      m.anisotropy = 0.9;
      m.entry_reflectance = 0.04;
      m.threads = th;
      rad_tally t;
      double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
      rad_mc_beam(&m, &geo, &spot, 1000000, (uint64_t)k + 1, 0, dep, (size_t)n, &t);
      double w1 = now(CLOCK_MONOTONIC), c1 = now(CLOCK_PROCESS_CPUTIME_ID);
      w[k] = 1.0 / (w1 - w0);
      c[k] = 1.0 / (c1 - c0);
    }
    printf("%7d  %16.2f  %26.2f\n", th, bench_median(w, reps), bench_median(c, reps));
  }
  if (slab_only)
    return 0;
  {
    /* the fast path: one kernel build (1e6 packets), then one apply per step */
    rad_medium m;
    rad_medium_defaults(&m);
    m.extinction = 20000.0;
    m.albedo = 0.9;
    m.anisotropy = 0.9;
    m.entry_reflectance = 0.04;
    m.threads = 1;
    rad_kernel k;
    memset(&k, 0, sizeof k);
    double w0 = now(CLOCK_MONOTONIC);
    rad_kernel_build(&k, &m, &bed, 50.8e-6, rad_kernel_reference_thickness(&bed), 1000000, 1);
    double tk = now(CLOCK_MONOTONIC) - w0, tapp[64], out;
    for (int q = 0; q < reps && q < 64; q++) {
      double a0 = now(CLOCK_MONOTONIC);
      rad_kernel_apply(&k, &bed, 100e-6 + 1e-6 * q, 100e-6, dep, &out);
      tapp[q] = now(CLOCK_MONOTONIC) - a0;
    }
    printf("method kernel: build (1e6 packets, 1 thread) %.2f s, apply per step %.2f ms\n", tk,
           1e3 * bench_median(tapp, reps));
    rad_kernel_free(&k);
  }
  free(dep);
  rad_bed_free(&bed);
  fig_iv_1_12();
  free(x);
  free(y);
  free(z);
  free(r);
  return 0;
}
