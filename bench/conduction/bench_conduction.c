/* Benchmark of the conduction kernels (explicit sub-cycled, implicit
 * Newton + PCG) on lattice beds, printing:
 *   1. cost per particle-step of each integrator (median of 5 repeats);
 *   2. error versus cost: a Gaussian surface source moving over a polymer
 *      (PA12) and a metal (SS316, Table III-2) bed; the peak temperature of a
 *      probe grain in the scan path against a tiny-step reference, for a range
 *      of steps, with the wall time (median of 3 repeats).
 * The source is what a surface radiation model gives: the absorbed intensity
 * (1 - R) I(r) at the step's mid time times pi R^2 on top-layer grains.
 * Usage: bench_conduction [quick]   (quick: fewer steps, one repeat) */
#include "conductance.h"
#include "explicit.h"
#include "implicit.h"
#include "system.h"
#include "thermal.h"

#include "../common/bench_median.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct material {
  const char *name;
  cc_thermal th;
  double rho, k, emissivity, h_conv;
} material;

typedef struct bed {
  int nx, ny, nz;
  double r;
  size_t n, m;
  size_t *pi, *pj;
  double *h, *mass, *source, *g_conv, *g_rad, *H, *T, *work;
  double *x, *y;
  const cc_thermal **th;
  cc_system sys;
  cc_workspace ws;
} bed;

static void bed_make(bed *b, int nx, int ny, int nz, double r, const material *mt, double T0,
                     double T_amb) {
  memset(b, 0, sizeof *b);
  b->nx = nx;
  b->ny = ny;
  b->nz = nz;
  b->r = r;
  b->n = (size_t)(nx * ny * nz);
  size_t cap = 3 * b->n;
  b->pi = calloc(cap, sizeof *b->pi);
  b->pj = calloc(cap, sizeof *b->pj);
  b->h = calloc(cap, sizeof *b->h);
  b->mass = calloc(b->n, sizeof(double));
  b->source = calloc(b->n, sizeof(double));
  b->g_conv = calloc(b->n, sizeof(double));
  b->g_rad = calloc(b->n, sizeof(double));
  b->H = calloc(b->n, sizeof(double));
  b->T = calloc(b->n, sizeof(double));
  b->work = calloc(4 * b->n, sizeof(double));
  b->x = calloc(b->n, sizeof(double));
  b->y = calloc(b->n, sizeof(double));
  b->th = calloc(b->n, sizeof *b->th);
  double H = cc_h_liu2017(mt->k, r, r);
  for (int z = 0; z < nz; z++)
    for (int y = 0; y < ny; y++)
      for (int x = 0; x < nx; x++) {
        size_t i = (size_t)(x + nx * (y + ny * z));
        b->th[i] = &mt->th;
        b->mass[i] = mt->rho * 4.0 / 3.0 * CC_PI * r * r * r;
        b->T[i] = T0;
        b->x[i] = r + 2 * r * x;
        b->y[i] = r + 2 * r * y;
        if (x + 1 < nx) {
          b->pi[b->m] = i, b->pj[b->m] = i + 1, b->h[b->m++] = H;
        }
        if (y + 1 < ny) {
          b->pi[b->m] = i, b->pj[b->m] = i + (size_t)nx, b->h[b->m++] = H;
        }
        if (z + 1 < nz) {
          b->pi[b->m] = i, b->pj[b->m] = i + (size_t)(nx * ny), b->h[b->m++] = H;
        }
        if (z == nz - 1) {
          b->g_conv[i] = 2 * CC_PI * r * r * mt->h_conv;
          b->g_rad[i] = 2 * CC_PI * r * r * mt->emissivity * CC_SIGMA;
        }
      }
  cc_system *s = &b->sys;
  s->g.n = b->n;
  s->g.m = b->m;
  s->g.pi = b->pi;
  s->g.pj = b->pj;
  s->g.h = b->h;
  s->th = b->th;
  s->mass = b->mass;
  s->source = b->source;
  s->g_conv = b->g_conv;
  s->g_rad = b->g_rad;
  s->t_amb = s->t_gas = s->t_plate = T_amb;
  for (size_t i = 0; i < b->n; i++)
    b->H[i] = cc_particle_energy(s, i, b->T[i]);
}

static void bed_free(bed *b) {
  free(b->pi);
  free(b->pj);
  free(b->h);
  free(b->mass);
  free(b->source);
  free(b->g_conv);
  free(b->g_rad);
  free(b->H);
  free(b->T);
  free(b->work);
  free(b->x);
  free(b->y);
  free(b->th);
  cc_workspace_free(&b->ws);
}

typedef struct beam {
  double P, w, v, absorbed, x0, x1, y;
} beam;

/* Surface source on the top layer at time t. */
static void deposit(bed *b, const beam *bm, double t) {
  double xb = bm->x0 + bm->v * t;
  int on = xb <= bm->x1;
  double I0 = 2.0 * bm->P / (CC_PI * bm->w * bm->w);
  size_t top0 = (size_t)(b->nx * b->ny * (b->nz - 1));
  for (size_t i = top0; i < b->n; i++) {
    double dx = b->x[i] - xb, dy = b->y[i] - bm->y;
    b->source[i] = on ? bm->absorbed * I0 * exp(-2.0 * (dx * dx + dy * dy) / (bm->w * bm->w)) *
                            CC_PI * b->r * b->r
                      : 0.0;
  }
}

typedef struct run_result {
  double peak, seconds;
  long steps, substeps, newton, cg;
  int failed;
} run_result;

/* implicit: 0 explicit, 1 backward Euler, 2 Crank-Nicolson */
static run_result run_scene(int nx, int ny, int nz, double r, const material *mt, double T0,
                            double T_amb, const beam *bm, double t_end, int implicit, double dt) {
  bed b;
  bed_make(&b, nx, ny, nz, r, mt, T0, T_amb);
  size_t probe = (size_t)(nx / 2 + nx * (ny / 2 + ny * (nz - 1)));
  run_result res = {0};
  res.peak = b.T[probe];
  cc_implicit_opts o = {1e-6, 50, 1e-10, 5000, implicit == 2 ? 0.5 : 1.0};
  cc_ledger led = {0};
  long steps = (long)ceil(t_end / dt - 1e-9);
  double h = t_end / (double)steps;
  double t0 = now();
  for (long s = 0; s < steps; s++) {
    deposit(&b, bm, (s + 0.5) * h);
    if (implicit) {
      cc_implicit_stats st;
      if (cc_implicit_step(&b.sys, h, &o, b.H, b.T, &b.ws, &led, &st)) {
        res.failed = 1;
        break;
      }
      res.newton += st.newton_iterations;
      res.cg += st.cg_iterations;
    } else {
      cc_explicit_stats st;
      if (cc_explicit_advance(&b.sys, h, 0.9, 100000000L, b.H, b.T, b.work, &led, &st)) {
        res.failed = 1;
        break;
      }
      res.substeps += st.substeps;
    }
    if (b.T[probe] > res.peak)
      res.peak = b.T[probe];
  }
  res.seconds = now() - t0;
  res.steps = steps;
  bed_free(&b);
  return res;
}

static void cost_per_particle_step(const material *mt, double r, double T0, int repeats,
                                   double implicit_dt_factor) {
  int nx = 30, ny = 30, nz = 10;
  bed b;
  bed_make(&b, nx, ny, nz, r, mt, T0, T0);
  /* a rough start so every row works */
  for (size_t i = 0; i < b.n; i++) {
    b.T[i] = T0 + 50.0 * sin(0.37 * (double)i);
    b.H[i] = cc_particle_energy(&b.sys, i, b.T[i]);
  }
  double limit = cc_explicit_stable_dt(&b.sys, b.T, b.work);
  double t_ex[9], t_im[9];
  long newton = 0, cg = 0;
  cc_implicit_opts o = {1e-6, 50, 1e-10, 5000, 1.0};
  for (int rep = 0; rep < repeats; rep++) {
    cc_ledger led = {0};
    cc_explicit_stats est;
    double t0 = now();
    cc_explicit_advance(&b.sys, 20 * limit, 0.9, 1000000, b.H, b.T, b.work, &led, &est);
    t_ex[rep] = (now() - t0) / ((double)est.substeps * (double)b.n);
    cc_implicit_stats ist;
    t0 = now();
    cc_implicit_step(&b.sys, implicit_dt_factor * limit, &o, b.H, b.T, &b.ws, &led, &ist);
    t_im[rep] = (now() - t0) / (double)b.n;
    newton = ist.newton_iterations;
    cg = ist.cg_iterations;
  }
  printf("%-6s %6zu particles: explicit %.1f ns per particle-substep (limit %.3e s); implicit at "
         "%gx the limit %.2f us per particle-step (%ld Newton, %ld CG iterations)\n",
         mt->name, b.n, 1e9 * bench_median(t_ex, repeats), limit, implicit_dt_factor,
         1e6 * bench_median(t_im, repeats), newton, cg);
  bed_free(&b);
}

static void error_table(const char *title, int nx, int ny, int nz, double r, const material *mt,
                        double T0, double T_amb, const beam *bm, double t_end, double ref_dt,
                        int ref_implicit, const double *dts, int n_dts, int repeats) {
  run_result ref = run_scene(nx, ny, nz, r, mt, T0, T_amb, bm, t_end, ref_implicit, ref_dt);
  printf("\n%s: %d grains, probe peak (reference, %s dt = %.1e s): %.3f K, %.2f s\n", title,
         nx * ny * nz, ref_implicit ? "implicit" : "explicit", ref_dt, ref.peak, ref.seconds);
  printf("  integrator  dt [s]    steps  sub-steps  Newton   CG       peak [K]    |error| [K]  "
         "seconds (median of %d)\n",
         repeats);
  static const char *scheme[] = {"explicit", "implicit", "crank-nic."};
  for (int implicit = 0; implicit <= 2; implicit++)
    for (int k = 0; k < n_dts; k++) {
      double secs[5];
      run_result rr = {0};
      for (int rep = 0; rep < repeats; rep++) {
        rr = run_scene(nx, ny, nz, r, mt, T0, T_amb, bm, t_end, implicit, dts[k]);
        secs[rep] = rr.seconds;
      }
      printf("  %-10s  %.1e  %6ld  %9ld  %6ld  %7ld  %10.3f  %11.3f  %8.4f%s\n", scheme[implicit],
             dts[k], rr.steps, rr.substeps, rr.newton, rr.cg, rr.peak, fabs(rr.peak - ref.peak),
             bench_median(secs, repeats), rr.failed ? "  (failed)" : "");
    }
}

int main(int argc, char **argv) {
  int quick = argc > 1 && strcmp(argv[1], "quick") == 0;
  int repeats = quick ? 1 : 5;
  /* PA12 (IV-1.3.1.2, IV-2): c 2500, k 0.13, rho 1030, L 90.8 kJ/kg over 448-507 K */
  material pa12 = {"PA12", {CC_PHASE_GAUSSIAN_CENTRED, 2500, 2500, 90.8e3, 448, 507, 0, 0, 0, 0, 0},
                   1030,   0.13,
                   0.9,    15.0};
  /* SS316 (Table III-2): c 500, k 40, rho 7800, L 285 kJ/kg at 1673 K, emissivity 0.2 */
  material ss316 = {"SS316", {CC_PHASE_ENTHALPY, 500, 500, 285e3, 1673, 1673, 0, 0, 0, 0, 0},
                    7800,    40.0,
                    0.2,     0.0};
  cc_thermal_prepare(&pa12.th);
  cc_thermal_prepare(&ss316.th);
  printf("== cost per particle-step (median of %d) ==\n", repeats);
  cost_per_particle_step(&pa12, 25e-6, 443.0, repeats, 10.0);
  cost_per_particle_step(&ss316, 15e-6, 300.0, repeats, 100.0);

  printf("\n== error versus cost ==\n");
  int rep = quick ? 1 : 3;
  /* polymer: 3 W, w = 250 um, 0.5 m/s (IV-2), R_e = 0.04 */
  {
    int nx = 24, ny = 12, nz = 6;
    double r = 25e-6, L = 2 * r * nx;
    beam bm = {3.0, 250e-6, 0.5, 0.96, 0.15 * L, 0.85 * L, r * ny};
    double t_end = 1.5 * (bm.x1 - bm.x0) / bm.v;
    double dts[] = {1e-5, 3e-5, 1e-4, 3e-4};
    error_table("PA12 bed, surface Gaussian 3 W, w 250 um, 0.5 m/s", nx, ny, nz, r, &pa12, 443.0,
                373.0, &bm, t_end, quick ? 1e-5 : 1e-6, 1, dts, quick ? 2 : 4, rep);
  }
  /* metal: 50 W, w = 70 um (140 um beam, Table III-2), 0.6 m/s, absorbed fraction 0.35 */
  {
    int nx = 24, ny = 12, nz = 6;
    double r = 15e-6, L = 2 * r * nx;
    beam bm = {50.0, 70e-6, 0.6, 0.35, 0.15 * L, 0.85 * L, r * ny};
    double t_end = 1.5 * (bm.x1 - bm.x0) / bm.v;
    double dts[] = {1e-6, 3e-6, 1e-5, 3e-5};
    error_table("SS316 bed, surface Gaussian 50 W, w 70 um, 0.6 m/s", nx, ny, nz, r, &ss316, 300.0,
                300.0, &bm, t_end, quick ? 1e-6 : 1e-7, 0, dts, quick ? 2 : 4, rep);
  }
  return 0;
}
