/* Event clock: sub-cycling (equal and adaptive sub-steps), exact event times,
 * slow modules, retries.
 * Fixture modules (clock_fixture.c) record what the clock did to them. */
#include "loader.h"
#include "sd_test.h"
#include "sim.h"
#include <float.h>
#include <string.h>

static double metric(sd_sim *s, const char *name) {
  for (size_t k = 0; k < s->n_metrics; k++)
    if (strcmp(s->metrics[k].name, name) == 0)
      return s->metrics[k].value;
  fprintf(stderr, "metric %s missing\n", name);
  return NAN;
}

static void base_pipeline(sd_pipeline *p, double end, double dt_max) {
  memset(p, 0, sizeof *p);
  p->path = "clock-test";
  for (int a = 0; a < 3; a++) {
    p->scene.lo[a] = 0;
    p->scene.hi[a] = 1e-3;
    p->scene.boundary[a] = SLSDEM_BOUNDARY_WALL;
  }
  p->scene.ambient_temperature = 300;
  p->run.end_time = end;
  p->run.dt_max = dt_max;
  p->run.dt_min = 1e-15;
  p->run.max_retries = 4;
  p->run.check_finite = 1;
}

static int run_modules(sd_loader *l, const char *const *names, size_t n, double end, double dt_max,
                       sd_sim *s, sd_pipeline *p, sd_module_cfg *cfg, sd_diag *d) {
  base_pipeline(p, end, dt_max);
  for (size_t k = 0; k < n; k++) {
    char why[2048];
    memset(&cfg[k], 0, sizeof cfg[k]);
    cfg[k].name = (char *)names[k];
    cfg[k].desc = sd_loader_get(l, names[k], why, sizeof why);
    if (!cfg[k].desc) {
      fprintf(stderr, "%s\n", why);
      return -1;
    }
  }
  p->modules = cfg;
  p->n_modules = n;
  int rc = sd_sim_init(s, p, l, d);
  if (rc == 0)
    rc = sd_sim_run(s);
  if (rc)
    fprintf(stderr, "%s", d->text ? d->text : "");
  return rc;
}

/* One module alone, macro steps of 1 us up to end. */
typedef struct one_run {
  sd_sim s;
  sd_pipeline p;
  sd_module_cfg cfg[1];
  sd_diag d;
} one_run;

static int run_one(sd_loader *l, const char *name, double end, one_run *r) {
  memset(r, 0, sizeof *r);
  const char *names[] = {name};
  return run_modules(l, names, 1, end, 1e-6, &r->s, &r->p, r->cfg, &r->d);
}

static void one_run_free(one_run *r) {
  sd_sim_free(&r->s);
  sd_diag_free(&r->d);
}

int main(int argc, char **argv) {
  if (argc < 2)
    return 2;
  const char *dirs[] = {argv[1]};
  sd_loader l;
  CHECK(sd_loader_init(&l, dirs, 1) == 0);

  /* 1. A module proposing 1e-9 s sub-cycles exactly 1000 times inside each
   *    1e-6 s macro step, and is never advanced past its proposal. */
  {
    sd_sim s;
    sd_pipeline p;
    sd_module_cfg cfg[1];
    sd_diag d = {0};
    const char *names[] = {"test.subcycle"};
    CHECK(run_modules(&l, names, 1, 1e-6, 1e-6, &s, &p, cfg, &d) == 0);
    CHECK(s.step == 1);
    CHECK(metric(&s, "test.subcycle.calls") == 1000);
    CHECK(metric(&s, "test.subcycle.dt_over_proposal") <= 1.0 + 1e-12);
    CHECK_REL(metric(&s, "test.subcycle.sum_dt"), 1e-6, 1e-12);
    CHECK(metric(&s, "test.subcycle.gaps") < 1e-12 * 1e-6); /* round-off only */
    /* without ADAPTIVE_SUBSTEPS: equal sub-steps, one proposal per macro step */
    CHECK(metric(&s, "test.subcycle.max_dt") - metric(&s, "test.subcycle.min_dt") <=
          8 * DBL_EPSILON * 1e-9);
    CHECK(s.inst[0].substeps == 1000);
    sd_sim_free(&s);
    sd_diag_free(&d);
  }
  /* 2. Macro + sub-cycling + slow together, with events at odd times: every
   *    event lands exactly, no module exceeds its proposal, time is covered
   *    without gaps. */
  {
    sd_sim s;
    sd_pipeline p;
    sd_module_cfg cfg[3];
    sd_diag d = {0};
    const char *names[] = {"test.subcycle", "test.macro", "test.slow"};
    CHECK(run_modules(&l, names, 3, 1e-5, 1e-6, &s, &p, cfg, &d) == 0);
    CHECK(s.t == 1e-5);
    CHECK(metric(&s, "test.macro.events") == 2);
    CHECK(metric(&s, "test.macro.event_time_error") == 0.0);
    CHECK(metric(&s, "test.macro.max_dt") <= 0.7e-6);
    CHECK(metric(&s, "test.macro.dt_over_proposal") <= 1.0);
    CHECK(metric(&s, "test.subcycle.dt_over_proposal") <= 1.0 + 1e-12);
    CHECK(metric(&s, "test.slow.dt_over_proposal") <= 1.0 + 1e-12);
    CHECK_REL(metric(&s, "test.macro.sum_dt"), 1e-5, 1e-12);
    CHECK_REL(metric(&s, "test.subcycle.sum_dt"), 1e-5, 1e-12);
    CHECK_REL(metric(&s, "test.slow.sum_dt"), 1e-5, 1e-12);
    /* budgets of 3.5 us, brought up to date at the events (3.3, 7.77 us) and the end */
    CHECK(metric(&s, "test.slow.calls") == 4);
    CHECK(metric(&s, "test.macro.gaps") < 1e-18);
    CHECK(metric(&s, "test.slow.gaps") < 1e-18);
    sd_sim_free(&s);
    sd_diag_free(&d);
  }
  /* 3. A recoverable error halves the step until the module accepts it. */
  {
    sd_sim s;
    sd_pipeline p;
    sd_module_cfg cfg[1];
    sd_diag d = {0};
    const char *names[] = {"test.retry"};
    CHECK(run_modules(&l, names, 1, 2e-6, 1e-6, &s, &p, cfg, &d) == 0);
    CHECK(metric(&s, "test.retry.max_dt") == 2.5e-7); /* 1e-6 halved twice */
    CHECK(s.rejected_steps > 0);
    CHECK_REL(metric(&s, "test.retry.sum_dt"), 2e-6, 1e-12);
    sd_sim_free(&s);
    sd_diag_free(&d);
  }
  /* 4. Without retries allowed, the same module stops the run with a message. */
  {
    sd_sim s;
    sd_pipeline p;
    sd_module_cfg cfg[1];
    sd_diag d = {0};
    base_pipeline(&p, 1e-6, 1e-6);
    char why[512];
    memset(cfg, 0, sizeof cfg);
    cfg[0].name = "test.retry";
    cfg[0].desc = sd_loader_get(&l, "test.retry", why, sizeof why);
    p.modules = cfg;
    p.n_modules = 1;
    p.run.max_retries = 0;
    CHECK(sd_sim_init(&s, &p, &l, &d) == 0);
    CHECK(sd_sim_run(&s) != 0);
    CHECK(d.text && strstr(d.text, "step too large for the fixture"));
    CHECK(d.text && strstr(d.text, "test.retry"));
    sd_sim_free(&s);
    sd_diag_free(&d);
  }
  /* 5. A non-finite value written by a module stops the run with a message
   *    naming the field, its creator and the particle. */
  {
    sd_sim s;
    sd_pipeline p;
    sd_module_cfg cfg[1];
    sd_diag d = {0};
    base_pipeline(&p, 1e-5, 1e-6);
    sd_bed_particle one = {5e-4, 5e-4, 5e-4, 1e-5, 0, 300};
    p.bed = &one;
    p.n_bed = 1;
    char why[512];
    memset(cfg, 0, sizeof cfg);
    cfg[0].name = "test.nan";
    cfg[0].desc = sd_loader_get(&l, "test.nan", why, sizeof why);
    p.modules = cfg;
    p.n_modules = 1;
    CHECK(sd_sim_init(&s, &p, &l, &d) == 0);
    CHECK(sd_sim_run(&s) == SLSDEM_ERR_NUMERIC);
    CHECK(s.step == 2); /* stopped after the step that wrote it */
    CHECK(d.text && strstr(d.text, "non-finite value nan in field 'test.nan.value'"));
    CHECK(d.text && strstr(d.text, "particle id 0"));
    sd_sim_free(&s);
    sd_diag_free(&d);
  }
  /* 6. ADAPTIVE_SUBSTEPS: the proposal is asked before every sub-step and
   *    changes with t (fixture fx_law: 4 ns, 1 ns from 1.25 us, then growing
   *    from 2 us), across three macro steps of 1 us. */
  {
    /* a constant proposal in the macro step: the even split, 1 us / 4 ns */
    one_run r;
    CHECK(run_one(&l, "test.adaptive", 1e-6, &r) == 0);
    CHECK(metric(&r.s, "test.adaptive.calls") == 250);
    /* equal but for the rounding of t: each is (end - t) / count */
    CHECK(metric(&r.s, "test.adaptive.max_dt") - metric(&r.s, "test.adaptive.min_dt") <=
          8 * DBL_EPSILON * 1e-6);
    one_run_free(&r);
  }
  {
    one_run r;
    const double end = 3e-6;
    CHECK(run_one(&l, "test.adaptive", end, &r) == 0);
    sd_sim *s = &r.s;
    CHECK(s->step == 3);
    double calls = metric(s, "test.adaptive.calls");
    fprintf(stderr, "adaptive: %.0f sub-steps in %lld macro steps, sub-steps %.4g .. %.4g s\n",
            calls, (long long)s->step, metric(s, "test.adaptive.min_dt"),
            metric(s, "test.adaptive.max_dt"));
    CHECK(metric(s, "test.adaptive.macro_steps") == 3);
    /* once per sub-step: the first by the step selection, the others by the
     * sub-stepping, each at the start of its sub-step */
    CHECK(metric(s, "test.adaptive.proposals") == calls);
    CHECK(metric(s, "test.adaptive.not_one_proposal") == 0);
    CHECK(s->inst[0].substeps == (int64_t)calls);
    /* no sub-step exceeds the proposal made for it (the ceil's 1e-12 margin) */
    CHECK(metric(s, "test.adaptive.dt_over_last_proposal") <= 1.0 + 1e-12);
    CHECK(metric(s, "test.adaptive.dt_over_proposal") <= 1.0 + 1e-12);
    CHECK(s->inst[0].max_subdt_over_proposal <= 1.0 + 1e-12);
    /* the sub-steps of each macro step sum to it (to the rounding of n
     * additions to t: sum_error is in those units), and the last lands on its
     * end within the clock's landing tolerance (a few rounding errors of t) */
    double tol = 8 * DBL_EPSILON * end;
    fprintf(stderr, "adaptive: sum error %.3g of n ulps, landing error %.3g s\n",
            metric(s, "test.adaptive.sum_error"), metric(s, "test.adaptive.landing_error"));
    CHECK(metric(s, "test.adaptive.sum_error") <= 1.0);
    CHECK(metric(s, "test.adaptive.landing_error") <= tol);
    CHECK(metric(s, "test.adaptive.gaps") <= tol);
    CHECK_REL(metric(s, "test.adaptive.sum_dt"), end, 1e-12);
    /* substep counts 0, 1, ... from each macro step's start, substep < nsub,
     * and substep == nsub - 1 exactly on the last sub-step of each */
    CHECK(metric(s, "test.adaptive.bad_index") == 0);
    CHECK(metric(s, "test.adaptive.unended") == 0);
    CHECK(metric(s, "test.adaptive.early_end") == 0);
    /* the step followed the proposal: 1 ns after the drop, more than 4 ns at
     * the end (the law reaches 11 ns) */
    CHECK(metric(s, "test.adaptive.min_dt") <= 1e-9 * (1.0 + 1e-12));
    CHECK(metric(s, "test.adaptive.max_dt") > 4e-9);
    one_run_free(&r);
  }
  sd_loader_free(&l);
  return sd_test_finish("unit_clock");
}
