/* bench_sintering [N_SIDE] — figures for docs/performance-sintering.md:
 *  1. error versus cost of the neck integrator against its tolerance (max
 *     relative error of x/a0 over tau = 0.01..5 against the Gauss-Kronrod
 *     reference, right-hand-side evaluations, time per contact-step),
 *     for three calling patterns: one call per sample interval, one call per
 *     dtau = 0.05 (a module called often), and Bellehumeur's model at L = 10;
 *  2. module cost per contact-step in the simulation: an N_SIDE^3 simple-cubic
 *     PA12-like bed held molten (isothermal conduction provides the
 *     temperature), sintering.viscous and sintering.viscoelastic, hook time
 *     over calls x contacts.
 * Every time is the median of 5 repeats. */
#include "../../modules/sintering/kernels/neck_integrator.h"
#include "harness.h"
#include "reference.h"

#include "../common/bench_median.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define REPEATS 5

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const double taus[] = {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 3.0, 5.0};
#define NTAU 10

/* One contact integrated from 0 to tau = 5; calls either at the sample times
 * (chunk <= 0) or every chunk in tau. Returns the max relative x/a0 error. */
static double run_contact(sd_neck_model model, double L, double rtol, double chunk,
                          const double *ref, sd_neck_stats *st) {
  double u = 0.0, h = 0.0, t = 0.0, worst = 0.0;
  for (int k = 0; k < NTAU; k++) {
    if (chunk <= 0) {
      sd_neck_integrate(model, L, rtol, taus[k] - t, &u, &h, st);
    } else {
      while (t + chunk < taus[k] * (1 - 1e-12)) {
        sd_neck_integrate(model, L, rtol, chunk, &u, &h, st);
        t += chunk;
      }
      sd_neck_integrate(model, L, rtol, taus[k] - t, &u, &h, st);
    }
    t = taus[k];
    double e = fabs(sd_neck_ratio(sqrt(u)) - ref[k]) / ref[k];
    worst = e > worst ? e : worst;
  }
  return worst;
}

static void error_vs_cost(void) {
  const double rtols[] = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9};
  struct {
    const char *label;
    sd_neck_model model;
    double L, chunk;
  } cases[] = {{"viscous, 10 calls", SD_NECK_VISCOUS, 0.0, 0.0},
               {"viscous, dtau 0.05/call", SD_NECK_VISCOUS, 0.0, 0.05},
               {"viscoelastic L=10, 10 calls", SD_NECK_VISCOELASTIC, 10.0, 0.0}};
  printf("## Integrator: error versus cost (tau = 0 .. 5, x/a0 at tau = 0.01 .. 5)\n\n");
  printf("| case | tolerance | max rel. error x/a0 | steps | rejected | rate evals | ns per "
         "contact to tau=5 |\n|---|---|---|---|---|---|---|\n");
  for (size_t c = 0; c < 3; c++) {
    double ref[NTAU];
    for (int k = 0; k < NTAU; k++)
      ref[k] = sd_neck_ratio(
          ref_theta_of_tau(taus[k], cases[c].model == SD_NECK_VISCOUS ? -1.0 : cases[c].L));
    for (size_t r = 0; r < sizeof rtols / sizeof rtols[0]; r++) {
      sd_neck_stats st = {0};
      double err = run_contact(cases[c].model, cases[c].L, rtols[r], cases[c].chunk, ref, &st);
      double times[REPEATS];
      const int reps = 2000;
      for (int q = 0; q < REPEATS; q++) {
        double t0 = now();
        for (int i = 0; i < reps; i++) {
          sd_neck_stats s2 = {0};
          run_contact(cases[c].model, cases[c].L, rtols[r], cases[c].chunk, ref, &s2);
        }
        times[q] = (now() - t0) / reps;
      }
      printf("| %s | %.0e | %.2e | %ld | %ld | %ld | %.0f |\n", cases[c].label, rtols[r], err,
             st.accepted, st.rejected, st.evals, 1e9 * bench_median(times, REPEATS));
    }
  }
  printf("\n");
}

static int module_cost(int side, int threads, const char *module, const char *model,
                       double *per_pair_step, double *pairs, double *calls, double *propose_share) {
  const double r = 25e-6;
  size_t n = (size_t)side * side * side;
  sd_bed_particle *bed = malloc(n * sizeof *bed);
  if (!bed)
    return -1;
  size_t k = 0;
  for (int i = 0; i < side; i++)
    for (int j = 0; j < side; j++)
      for (int l = 0; l < side; l++)
        bed[k++] = (sd_bed_particle){(2 * i + 1) * r, (2 * j + 1) * r, (2 * l + 1) * r, r, 0, 480};
  const char *dirs[] = {SINTERING_BENCH_MODULE_DIR};
  const char *mat[] = {"density=1030",
                       "heat_capacity=2500",
                       "conductivity=0.13",
                       "melting_temperature=457.15",
                       "crystallisation_temperature=423",
                       "surface_tension=0.03",
                       "viscosity=1000",
                       "relaxation_time=0.1",
                       NULL};
  const char *cond[] = {"integrator=implicit", "surface_losses=false", NULL};
  char mp[64];
  snprintf(mp, sizeof mp, "model=%s", model ? model : "full");
  const char *sint_ve[] = {"viscosity_law=constant", "max_proposal=0.05", mp, NULL};
  const char *sint_v[] = {"viscosity_law=constant", "max_proposal=0.05", NULL};
  double per[REPEATS], prop[REPEATS];
  int rc = 0;
  for (int q = 0; q < REPEATS && rc == 0; q++) {
    hx_run h;
    rc |= hx_init(&h, dirs, 1, 1.0, 0.05);
    h.pipe.run.threads = threads;
    for (int a = 0; a < 3; a++) {
      h.pipe.scene.lo[a] = 0;
      h.pipe.scene.hi[a] = 2 * r * side;
    }
    rc |= hx_material(&h, "pa12", mat);
    rc |= hx_module(&h, "conduction.contact", cond);
    rc |= hx_module(&h, module, model ? sint_ve : sint_v);
    rc |= hx_bed(&h, n, bed);
    if (rc == 0)
      rc = hx_run_to_end(&h);
    if (rc == 0) {
      const sd_instance *in = hx_instance(&h, module);
      *pairs = (double)h.sim.pairs.set.n;
      *calls = (double)in->calls;
      per[q] = in->wall_phase[SLSDEM_PHASE_SINTERING] / (*calls * *pairs);
      prop[q] = in->wall_other / (in->wall_phase[SLSDEM_PHASE_SINTERING] + in->wall_other);
    }
    hx_free(&h);
  }
  free(bed);
  *per_pair_step = bench_median(per, REPEATS);
  *propose_share = bench_median(prop, REPEATS);
  return rc;
}

int main(int argc, char **argv) {
  int side = argc > 1 ? atoi(argv[1]) : 16;
  error_vs_cost();
  printf("## Module cost per contact-step (%d^3 simple-cubic bed held molten, 1 s, "
         "max_proposal 0.05 s)\n\n",
         side);
  printf("| module | threads | contacts in list | calls | ns per contact-step (hook) |\n"
         "|---|---|---|---|---|\n");
  struct {
    const char *module, *model;
  } cases[] = {{"sintering.viscous", NULL},
               {"sintering.viscoelastic", "full"},
               {"sintering.viscoelastic", "small_angle"}};
  for (size_t c = 0; c < 6; c++) {
    double per, pairs, calls, share;
    int threads = c < 3 ? 1 : 2;
    if (module_cost(side, threads, cases[c % 3].module, cases[c % 3].model, &per, &pairs, &calls,
                    &share)) {
      fprintf(stderr, "bench: run of %s failed\n", cases[c % 3].module);
      return 1;
    }
    (void)share; /* the clock does not time the proposals of SLOW modules */
    printf("| %s%s%s | %d | %.0f | %.0f | %.0f |\n", cases[c % 3].module,
           cases[c % 3].model ? " " : "", cases[c % 3].model ? cases[c % 3].model : "", threads,
           pairs, calls, 1e9 * per);
  }
  return 0;
}
