/* Test modules for the event clock, one per CLOCK_FIXTURE kind:
 *   1 test.subcycle  SUBCYCLE, proposes 1e-9 s
 *   2 test.macro     MACRO, proposes a fixed step, schedules two odd-time events
 *   3 test.slow      SLOW, proposes 3.5e-6 s
 *   4 test.retry     MACRO, asks for a retry while dt > 2.5e-7 s
 *   5 test.nan       MACRO, writes a NaN into its field at its third call
 *   6 test.adaptive  SUBCYCLE with ADAPTIVE_SUBSTEPS, proposes a step that
 *                    depends on t (see fx_law) and records each proposal
 * Each records what the clock did to it as metrics, which the test reads. */
#include <float.h>
#include <math.h>
#include <slsdem/slsdem.h>
#include <stdlib.h>

typedef struct fixture {
  double calls, max_dt, min_dt, sum_dt, last_end, gaps, events, event_time_error, retries;
  double elapsed_over_budget;
  /* adaptive sub-steps: proposals made, proposals since the last sub-step,
   * the last one, and what the sub-steps of each macro step did */
  double proposals, pending, last_proposal;
  double dt_over_last_proposal, not_one_proposal, bad_index, unended, early_end;
  double macro_steps, macro_start, macro_sum, macro_carry, macro_n, macro_end;
  double sum_error, landing_error;
  int64_t macro;
  int ended; /* the current macro step has had its last sub-step */
} fixture;

static int fx_create(const slsdem_host *host, void **self) {
  (void)host;
  fixture *f = calloc(1, sizeof *f);
  if (!f)
    return SLSDEM_ERR_NOMEM;
  f->min_dt = INFINITY;
  f->macro = -1;
  f->ended = 1;
  *self = f;
  return 0;
}
static void fx_destroy(void *self) { free(self); }

#if CLOCK_FIXTURE == 6
/* A step that falls in the middle of a macro step (4 ns, then 1 ns from
 * 1.25 us) and then grows smoothly (1 ns + 10 ns per 1 us from 2 us). */
static double fx_law(double t) {
  if (t < 1.25e-6)
    return 4e-9;
  if (t < 2e-6)
    return 1e-9;
  return 1e-9 * (1.0 + (t - 2e-6) / 1e-7);
}
#endif

static double fx_propose(void *self, const slsdem_host *host, double t) {
  (void)self;
  (void)host;
  (void)t;
#if CLOCK_FIXTURE == 6
  fixture *f = self;
  f->proposals++;
  f->pending++;
  f->last_proposal = fx_law(t);
  return f->last_proposal;
#elif CLOCK_FIXTURE == 1
  return 1e-9;
#elif CLOCK_FIXTURE == 2
  return 0.7e-6;
#elif CLOCK_FIXTURE == 3
  return 3.5e-6;
#else
  return 1e-6;
#endif
}

#if CLOCK_FIXTURE == 6
/* The macro step a sub-step closes ends where the next macro step starts
 * (the clock's time then), or at the end of the run. */
static void close_macro(fixture *f, double t_end) {
  if (f->macro < 0)
    return;
  if (!f->ended)
    f->unended++;
  /* in units of the rounding the clock makes: each t += dt rounds by at most
   * half an ulp of t, so n sub-steps cover their span to n ulps */
  double ulps = DBL_EPSILON * fabs(t_end) * f->macro_n;
  f->sum_error = fmax(f->sum_error, fabs(f->macro_sum - (t_end - f->macro_start)) / ulps);
  f->landing_error = fmax(f->landing_error, fabs(f->macro_end - t_end));
}

static void adaptive_record(fixture *f, const slsdem_host *host, const slsdem_step *step) {
  if (step->step != f->macro) { /* the first sub-step of a macro step */
    double t0 = host->time(host->ctx);
    close_macro(f, t0);
    f->macro = step->step;
    f->macro_steps++;
    f->macro_start = t0;
    f->macro_sum = 0.0;
    f->macro_carry = 0.0;
    f->macro_n = 0.0;
    f->ended = 0;
    if (step->substep != 0 || step->t != t0)
      f->bad_index++;
  } else if (f->ended) {
    f->early_end++; /* a sub-step after the one that said it was the last */
  }
  /* exactly one proposal for each sub-step, made at its start */
  if (f->pending != 1)
    f->not_one_proposal++;
  f->pending = 0;
  f->dt_over_last_proposal = fmax(f->dt_over_last_proposal, step->dt / f->last_proposal);
  if (step->substep < 0 || step->substep >= step->nsub)
    f->bad_index++;
  /* compensated sum: the test measures the clock's rounding, not this sum's */
  double y = step->dt - f->macro_carry, sum = f->macro_sum + y;
  f->macro_carry = (sum - f->macro_sum) - y;
  f->macro_sum = sum;
  f->macro_n++;
  f->macro_end = step->t + step->dt;
  f->ended = step->substep == step->nsub - 1;
}
#endif

static int fx_hook(void *self, const slsdem_host *host, const slsdem_step *step) {
  fixture *f = self;
#if CLOCK_FIXTURE == 5
  if (f->calls == 2 && host->particle_count(host->ctx) > 0)
    host->field_real(host->ctx, "test.nan.value", 0)[0] = NAN;
#endif
#if CLOCK_FIXTURE == 4
  if (step->dt > 2.5e-7) {
    f->retries++;
    host->report(host->ctx, SLSDEM_RETRY_STEP_TOO_LARGE, "step too large for the fixture", NULL,
                 NULL);
    return SLSDEM_RETRY_STEP_TOO_LARGE;
  }
#endif
  f->calls++;
  f->sum_dt += step->dt;
  if (step->dt > f->max_dt)
    f->max_dt = step->dt;
  if (step->dt < f->min_dt)
    f->min_dt = step->dt;
  /* contiguity: each call starts where the previous ended */
  if (f->calls > 1)
    f->gaps += fabs(step->t - f->last_end);
  f->last_end = step->t + step->dt;
#if CLOCK_FIXTURE == 6
  adaptive_record(f, host, step);
  double budget = f->last_proposal;
#else
  double budget = fx_propose(self, host, step->t);
#endif
  if (step->dt / budget > f->elapsed_over_budget)
    f->elapsed_over_budget = step->dt / budget;
  return 0;
}

static int fx_setup(void *self, const slsdem_host *host) {
  (void)self;
#if CLOCK_FIXTURE == 2
  host->schedule_event(host->ctx, "test.probe", 3.3e-6, 0);
  host->schedule_event(host->ctx, "test.probe", 7.77e-6, 1);
#else
  (void)host;
#endif
  return 0;
}

static int fx_event(void *self, const slsdem_host *host, const slsdem_event *ev) {
  fixture *f = self;
  static const double want[2] = {3.3e-6, 7.77e-6};
  f->events++;
  if (ev->index >= 0 && ev->index < 2)
    f->event_time_error += fabs(host->time(host->ctx) - want[ev->index]);
  return 0;
}

static int fx_finish(void *self, const slsdem_host *host) {
  fixture *f = self;
#if CLOCK_FIXTURE == 6
  close_macro(f, host->time(host->ctx));
  const struct {
    const char *name;
    double value;
    const char *unit;
  } out[] = {
      {"proposals", f->proposals, "1"},
      {"dt_over_last_proposal", f->dt_over_last_proposal, "1"},
      {"not_one_proposal", f->not_one_proposal, "1"},
      {"bad_index", f->bad_index, "1"},
      {"unended", f->unended, "1"},
      {"early_end", f->early_end, "1"},
      {"macro_steps", f->macro_steps, "1"},
      {"sum_error", f->sum_error, "1"},
      {"landing_error", f->landing_error, "s"},
  };
  for (size_t k = 0; k < sizeof out / sizeof out[0]; k++)
    host->metric_set(host->ctx, out[k].name, out[k].value, out[k].unit);
#endif
  host->metric_set(host->ctx, "calls", f->calls, "1");
  host->metric_set(host->ctx, "max_dt", f->max_dt, "s");
  host->metric_set(host->ctx, "min_dt", f->min_dt, "s");
  host->metric_set(host->ctx, "sum_dt", f->sum_dt, "s");
  host->metric_set(host->ctx, "gaps", f->gaps, "s");
  host->metric_set(host->ctx, "events", f->events, "1");
  host->metric_set(host->ctx, "event_time_error", f->event_time_error, "s");
  host->metric_set(host->ctx, "retries", f->retries, "1");
  host->metric_set(host->ctx, "dt_over_proposal", f->elapsed_over_budget, "1");
  return 0;
}

static const char *const fx_events[] = {"test.probe"};

#if CLOCK_FIXTURE == 1
#define FX_NAME "test.subcycle"
#define FX_RATE SLSDEM_RATE_SUBCYCLE
#define FX_PHASE SLSDEM_PHASE_MOTION
#define FX_FLAGS 0
#elif CLOCK_FIXTURE == 2
#define FX_NAME "test.macro"
#define FX_RATE SLSDEM_RATE_MACRO
#define FX_PHASE SLSDEM_PHASE_HEAT_FLUXES
#define FX_FLAGS 0
#elif CLOCK_FIXTURE == 3
#define FX_NAME "test.slow"
#define FX_RATE SLSDEM_RATE_SLOW
#define FX_PHASE SLSDEM_PHASE_SINTERING
#define FX_FLAGS 0
#elif CLOCK_FIXTURE == 4
#define FX_NAME "test.retry"
#define FX_RATE SLSDEM_RATE_MACRO
#define FX_PHASE SLSDEM_PHASE_TEMPERATURE
#define FX_FLAGS SLSDEM_MODULE_MAY_RETRY
#elif CLOCK_FIXTURE == 5
#define FX_NAME "test.nan"
#define FX_RATE SLSDEM_RATE_MACRO
#define FX_PHASE SLSDEM_PHASE_TEMPERATURE
#define FX_FLAGS 0
#else
#define FX_NAME "test.adaptive"
#define FX_RATE SLSDEM_RATE_SUBCYCLE
#define FX_PHASE SLSDEM_PHASE_MOTION
#define FX_FLAGS SLSDEM_MODULE_ADAPTIVE_SUBSTEPS
#endif

static const slsdem_field_spec fx_fields[] = {
    {FX_NAME ".value", SLSDEM_FIELD_REAL, 1, "1", SLSDEM_CREATE, SLSDEM_FIELD_OUTPUT, 1.0,
     "a value the nan fixture spoils"},
};

static const slsdem_module_descriptor fixture_descriptor = {
    .header = SLSDEM_ABI_HEADER_INIT(slsdem_module_descriptor),
    .name = FX_NAME,
    .version = "1.0.0",
    .summary = "event-clock test fixture",
    .rate = FX_RATE,
    .flags = FX_FLAGS,
    .fields = fx_fields,
    .n_fields = 1,
    .events = fx_events,
    .n_events = 1,
    .create = fx_create,
    .destroy = fx_destroy,
    .setup = fx_setup,
    .propose_dt = fx_propose,
    .phase = {[FX_PHASE] = fx_hook},
    .on_event = fx_event,
    .finish = fx_finish,
};
SLSDEM_MODULE_DEFINE(fixture_descriptor)
