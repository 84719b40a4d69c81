/* The simulation and its event clock (see sim.h for the step order). */
#include "host_impl.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

static const char *const standard_fields[] = {
    "velocity",    "force",  "angular_velocity", "torque",          "temperature",      "enthalpy",
    "heat_source", "molten", "ever_molten",      "time_above_melt", "peak_temperature", "exposed"};
static const char *const standard_pair_fields[] = {"neck_radius", "neck_angle"};

const char *sd_phase_name(int phase) {
  static const char *const names[SLSDEM_PHASE_COUNT] = {
      "motion", "heat_sources", "heat_fluxes", "temperature", "sintering", "diagnostics"};
  if (phase >= 0 && phase < SLSDEM_PHASE_COUNT)
    return names[phase];
  return "clock";
}

static double now_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static sd_mark pipe_mark(const sd_sim *s) {
  sd_mark m = {s->pipe ? s->pipe->path : NULL, 0, 0};
  return m;
}

/* ---------- events: a binary heap on (time, seq) ---------- */

static int event_before(const sd_event *a, const sd_event *b) {
  return a->time < b->time || (a->time == b->time && a->seq < b->seq);
}

int sd_sim_push_event(sd_sim *s, const char *name, double t, int64_t index) {
  if (s->n_events == s->cap_events) {
    size_t cap = s->cap_events ? 2 * s->cap_events : 64;
    sd_event *e = realloc(s->events, cap * sizeof *e);
    if (!e)
      return SLSDEM_ERR_NOMEM;
    s->events = e;
    s->cap_events = cap;
  }
  sd_event ev = {t, s->event_seq++, strdup(name), index};
  if (!ev.name)
    return SLSDEM_ERR_NOMEM;
  size_t i = s->n_events++;
  while (i > 0) {
    size_t parent = (i - 1) / 2;
    if (!event_before(&ev, &s->events[parent]))
      break;
    s->events[i] = s->events[parent];
    i = parent;
  }
  s->events[i] = ev;
  return 0;
}

static sd_event pop_event(sd_sim *s) {
  sd_event top = s->events[0];
  sd_event last = s->events[--s->n_events];
  size_t i = 0;
  for (;;) {
    size_t l = 2 * i + 1, r = l + 1, m = i;
    const sd_event *best = &last;
    if (l < s->n_events && event_before(&s->events[l], best)) {
      m = l;
      best = &s->events[l];
    }
    if (r < s->n_events && event_before(&s->events[r], best))
      m = r;
    if (m == i)
      break;
    s->events[i] = s->events[m];
    i = m;
  }
  if (s->n_events > 0)
    s->events[i] = last;
  return top;
}

int sd_sim_raise(sd_sim *s, const char *name, int64_t index) {
  if (s->n_raised == s->cap_raised) {
    size_t cap = s->cap_raised ? 2 * s->cap_raised : 8;
    sd_event *e = realloc(s->raised, cap * sizeof *e);
    if (!e)
      return SLSDEM_ERR_NOMEM;
    s->raised = e;
    s->cap_raised = cap;
  }
  sd_event ev = {s->t, s->event_seq++, strdup(name), index};
  if (!ev.name)
    return SLSDEM_ERR_NOMEM;
  s->raised[s->n_raised++] = ev;
  return 0;
}

/* ---------- ledger, metrics, series, state blobs ---------- */

void sd_sim_ledger_add(sd_sim *s, const char *name, double value, double variance) {
  for (size_t k = 0; k < s->n_ledger; k++)
    if (strcmp(s->ledger[k].name, name) == 0) {
      s->ledger[k].value += value;
      s->ledger[k].variance += variance;
      return;
    }
  sd_ledger_term *t = realloc(s->ledger, (s->n_ledger + 1) * sizeof *t);
  if (!t)
    return;
  s->ledger = t;
  t[s->n_ledger].name = strdup(name);
  t[s->n_ledger].value = value;
  t[s->n_ledger].variance = variance;
  if (t[s->n_ledger].name)
    s->n_ledger++;
}

const sd_ledger_term *sd_sim_ledger(const sd_sim *s, const char *name) {
  for (size_t k = 0; k < s->n_ledger; k++)
    if (strcmp(s->ledger[k].name, name) == 0)
      return &s->ledger[k];
  return NULL;
}

void sd_sim_metric_set(sd_sim *s, const char *name, double value, const char *unit) {
  for (size_t k = 0; k < s->n_metrics; k++)
    if (strcmp(s->metrics[k].name, name) == 0) {
      s->metrics[k].value = value;
      return;
    }
  sd_metric *m = realloc(s->metrics, (s->n_metrics + 1) * sizeof *m);
  if (!m)
    return;
  s->metrics = m;
  m[s->n_metrics].name = strdup(name);
  m[s->n_metrics].unit = strdup(unit ? unit : "");
  m[s->n_metrics].value = value;
  s->n_metrics++;
}

void sd_sim_series_add(sd_sim *s, const char *name, double value, const char *unit) {
  sd_series_sample *m = realloc(s->series, (s->n_series + 1) * sizeof *m);
  if (!m)
    return;
  s->series = m;
  m[s->n_series].name = strdup(name);
  m[s->n_series].unit = strdup(unit ? unit : "");
  m[s->n_series].time = s->current_phase >= 0 ? s->t_end_step : s->t;
  m[s->n_series].value = value;
  s->n_series++;
}

static void series_clear(sd_sim *s, size_t keep) {
  for (size_t k = keep; k < s->n_series; k++) {
    free(s->series[k].name);
    free(s->series[k].unit);
  }
  s->n_series = keep;
}

static void blobs_clear(sd_sim *s) {
  for (size_t k = 0; k < s->n_blobs; k++) {
    free(s->blobs[k].owner);
    free(s->blobs[k].key);
    free(s->blobs[k].data);
  }
  free(s->blobs);
  s->blobs = NULL;
  s->n_blobs = 0;
}

int sd_sim_blob_put(sd_sim *s, const char *owner, const char *key, const void *data, size_t n) {
  sd_blob_mem *b = realloc(s->blobs, (s->n_blobs + 1) * sizeof *b);
  if (!b)
    return SLSDEM_ERR_NOMEM;
  s->blobs = b;
  sd_blob_mem *x = &b[s->n_blobs];
  x->owner = strdup(owner);
  x->key = strdup(key);
  x->data = malloc(n ? n : 1);
  x->bytes = n;
  if (!x->owner || !x->key || !x->data) {
    free(x->owner);
    free(x->key);
    free(x->data);
    return SLSDEM_ERR_NOMEM;
  }
  if (n)
    memcpy(x->data, data, n);
  s->n_blobs++;
  return 0;
}

int sd_sim_blob_get(sd_sim *s, const char *owner, const char *key, void *data, size_t n) {
  for (size_t k = 0; k < s->n_blobs; k++)
    if (!strcmp(s->blobs[k].owner, owner) && !strcmp(s->blobs[k].key, key)) {
      if (s->blobs[k].bytes != n)
        return 1;
      if (n)
        memcpy(data, s->blobs[k].data, n);
      return 0;
    }
  return 1;
}

/* The clock's own state, then each module's (save hooks). */
typedef struct clock_state {
  double t, last_dt;
  int64_t step;
  uint64_t event_seq;
} clock_state;

int sd_sim_save_state(sd_sim *s) {
  blobs_clear(s);
  clock_state cs = {s->t, s->last_dt, s->step, s->event_seq};
  int rc = sd_sim_blob_put(s, "core", "clock", &cs, sizeof cs);
  /* pending events, flattened: times, seqs, indices and names */
  for (size_t k = 0; rc == 0 && k < s->n_events; k++) {
    char key[64];
    snprintf(key, sizeof key, "event.%06zu", k);
    size_t nl = strlen(s->events[k].name);
    size_t bytes = sizeof(double) + sizeof(uint64_t) + sizeof(int64_t) + nl;
    char *buf = malloc(bytes);
    if (!buf)
      return SLSDEM_ERR_NOMEM;
    memcpy(buf, &s->events[k].time, sizeof(double));
    memcpy(buf + 8, &s->events[k].seq, sizeof(uint64_t));
    memcpy(buf + 16, &s->events[k].index, sizeof(int64_t));
    memcpy(buf + 24, s->events[k].name, nl);
    rc = sd_sim_blob_put(s, "core", key, buf, bytes);
    free(buf);
  }
  for (size_t k = 0; rc == 0 && k < s->n_inst; k++) {
    sd_instance *in = &s->inst[k];
    double st[3] = {(double)in->active, in->slow_budget, in->slow_elapsed};
    char key[128];
    snprintf(key, sizeof key, "instance.%s", in->desc->name);
    rc = sd_sim_blob_put(s, "core", key, st, sizeof st);
    if (rc == 0 && in->desc->save) {
      in->ctx.in_state_io = 1;
      rc = in->desc->save(in->self, &in->host);
      in->ctx.in_state_io = 0;
    }
  }
  return rc;
}

static int has_event(const sd_sim *s, const char *name, int with_index) {
  for (size_t k = 0; k < s->n_events; k++)
    if (!strcmp(s->events[k].name, name) && (!with_index || s->events[k].index >= 0))
      return 1;
  return 0;
}

/* The next frame and checkpoint after now, if none is queued (index k at
 * k x every, as the chains in deliver() number them). */
static int restart_chains(sd_sim *s) {
  const sd_pipeline *p = s->pipe;
  double every = p->output.frame_every;
  int rc = 0;
  if (p->output.file && every > 0 && !has_event(s, "output", 1)) {
    int64_t k = (int64_t)floor(s->t / every * (1.0 + 1e-12)) + 1;
    double next = (double)k * every;
    if (next <= p->run.end_time * (1 + 1e-12))
      rc = sd_sim_push_event(s, "output", next < p->run.end_time ? next : p->run.end_time, k);
  }
  double ck = p->output.checkpoint_every;
  if (rc == 0 && p->output.checkpoint_file && ck > 0 && !has_event(s, "checkpoint", 0)) {
    int64_t k = (int64_t)floor(s->t / ck * (1.0 + 1e-12)) + 1;
    double next = (double)k * ck;
    if (next <= p->run.end_time * (1 + 1e-12))
      rc = sd_sim_push_event(s, "checkpoint", next < p->run.end_time ? next : p->run.end_time, k);
  }
  return rc;
}

int sd_sim_load_state(sd_sim *s) {
  clock_state cs;
  uint64_t end_seq = 0;
  if (sd_sim_blob_get(s, "core", "clock", &cs, sizeof cs) != 0)
    return SLSDEM_ERR_INVALID;
  s->t = cs.t;
  s->last_dt = cs.last_dt;
  s->step = cs.step;
  while (s->n_events > 0) {
    sd_event e = pop_event(s);
    free(e.name);
  }
  for (size_t k = 0; k < s->n_blobs; k++) {
    const sd_blob_mem *b = &s->blobs[k];
    if (strcmp(b->owner, "core") || strncmp(b->key, "event.", 6) || b->bytes < 24)
      continue;
    double t;
    uint64_t seq;
    int64_t index;
    memcpy(&t, b->data, 8);
    memcpy(&seq, (char *)b->data + 8, 8);
    memcpy(&index, (char *)b->data + 16, 8);
    char *name = strndup((char *)b->data + 24, b->bytes - 24);
    if (!name)
      return SLSDEM_ERR_NOMEM;
    if (!strcmp(name, "end")) { /* the end is this run's (run.end_time), not the saved run's */
      end_seq = seq;
      free(name);
      continue;
    }
    s->event_seq = seq;
    int rc = sd_sim_push_event(s, name, t, index);
    free(name);
    if (rc)
      return rc;
  }
  s->event_seq = end_seq;
  int rc_end = sd_sim_push_event(s, "end", s->pipe->run.end_time, -1);
  s->event_seq = cs.event_seq;
  if (rc_end)
    return rc_end;
  /* a run restarted with a later end: the saved run's frame and checkpoint
   * chains stopped at its own end, so start them again from now */
  if ((rc_end = restart_chains(s)) != 0)
    return rc_end;
  for (size_t k = 0; k < s->n_inst; k++) {
    sd_instance *in = &s->inst[k];
    double st[3];
    char key[128];
    snprintf(key, sizeof key, "instance.%s", in->desc->name);
    if (sd_sim_blob_get(s, "core", key, st, sizeof st) == 0) {
      in->active = st[0] != 0;
      in->slow_budget = st[1];
      in->slow_elapsed = st[2];
    }
    if (in->desc->load) {
      in->ctx.in_state_io = 1;
      int rc = in->desc->load(in->self, &in->host);
      in->ctx.in_state_io = 0;
      if (rc > 0) { /* state_read: a key absent, or of another size */
        sd_diag_error(s->diag, pipe_mark(s),
                      "a saved key is missing or has another size: the checkpoint was written by "
                      "another version of the module",
                      "restart from a checkpoint written by this version",
                      "module %s could not read its saved state", in->desc->name);
        return SLSDEM_ERR_INVALID;
      }
      if (rc)
        return rc;
    }
  }
  return 0;
}

/* ---------- setup ---------- */

static int name_in(const char *name, const char *const *list, size_t n) {
  for (size_t k = 0; k < n; k++)
    if (strcmp(name, list[k]) == 0)
      return 1;
  return 0;
}

static int prefixed_by(const char *name, const char *module) {
  size_t n = strlen(module);
  return strncmp(name, module, n) == 0 && name[n] == '.' && name[n + 1] != '\0';
}

static int register_fields(sd_sim *s, sd_field_set *set, const sd_instance *in,
                           const slsdem_field_spec *specs, size_t n, int pair) {
  const char *const *std = pair ? standard_pair_fields : standard_fields;
  size_t n_std = pair ? SLSDEM_COUNT(standard_pair_fields) : SLSDEM_COUNT(standard_fields);
  for (size_t k = 0; k < n; k++) {
    const slsdem_field_spec *f = &specs[k];
    if (!(f->access & SLSDEM_CREATE))
      continue;
    if (!name_in(f->name, std, n_std) && !prefixed_by(f->name, in->desc->name)) {
      sd_diag_error(s->diag, in->cfg->mark, NULL,
                    "prefix private fields with the module name, or use a standard name "
                    "(docs/abi.md lists them)",
                    "module %s creates %sfield '%s', which is neither standard nor named "
                    "'%s.<name>'",
                    in->desc->name, pair ? "pair " : "", f->name, in->desc->name);
      return SLSDEM_ERR_INVALID;
    }
    char why[512];
    if (!sd_field_set_register(set, f->name, f->type, f->components, f->unit, f->flags, f->initial,
                               in->desc->name, why, sizeof why)) {
      sd_diag_error(s->diag, in->cfg->mark, NULL,
                    "two modules disagree on a field: check their documentation", "%s", why);
      return SLSDEM_ERR_INVALID;
    }
  }
  return 0;
}

static int check_producers(sd_sim *s, const sd_field_set *set, const sd_instance *in,
                           const slsdem_field_spec *specs, size_t n, int pair) {
  for (size_t k = 0; k < n; k++) {
    const slsdem_field_spec *f = &specs[k];
    if ((f->access & (SLSDEM_READ | SLSDEM_WRITE)) && !(f->access & SLSDEM_CREATE) &&
        !sd_field_set_find(set, f->name)) {
      sd_diag_error(s->diag, in->cfg->mark, NULL,
                    "add a module that provides it to the pipeline ('slsdem modules' shows what "
                    "each module creates)",
                    "module %s %s %sfield '%s', but no module in the pipeline creates it",
                    in->desc->name, (f->access & SLSDEM_WRITE) ? "writes" : "reads",
                    pair ? "pair " : "", f->name);
      return SLSDEM_ERR_INVALID;
    }
  }
  return 0;
}

static void schedule_initial_events(sd_sim *s) {
  const sd_pipeline *p = s->pipe;
  for (size_t k = 0; k < p->n_layers; k++)
    sd_sim_push_event(s, "layer.deposit", p->layers[k].time, (int64_t)k);
  for (size_t k = 0; k < p->laser.n_vectors; k++) {
    sd_sim_push_event(s, "laser.segment", p->laser.vectors[k].t0, (int64_t)k);
    sd_sim_push_event(s, "laser.segment", p->laser.vectors[k].t1, (int64_t)k);
  }
  if (p->output.file) {
    sd_sim_push_event(s, "output", 0.0, 0);
    for (size_t k = 0; k < p->output.n_frame_times; k++)
      if (p->output.frame_times[k] > 0 && p->output.frame_times[k] <= p->run.end_time)
        sd_sim_push_event(s, "output", p->output.frame_times[k], -1);
  }
  if (p->output.checkpoint_file && p->output.checkpoint_every > 0)
    sd_sim_push_event(s, "checkpoint", p->output.checkpoint_every, 1);
  sd_sim_push_event(s, "end", p->run.end_time, -1);
}

int sd_sim_init(sd_sim *s, const sd_pipeline *pipe, sd_loader *loader, sd_diag *diag) {
  memset(s, 0, sizeof *s);
  s->pipe = pipe;
  s->loader = loader;
  s->diag = diag;
  s->current_phase = -1;
  s->current_layer = -1;
  if (sd_particles_init(&s->particles) != 0)
    return SLSDEM_ERR_NOMEM;
  double skin = pipe->run.skin;
  if (skin <= 0) {
    double rmin = INFINITY;
    for (size_t k = 0; k < pipe->n_bed; k++)
      if (pipe->bed[k].radius < rmin)
        rmin = pipe->bed[k].radius;
    skin = isfinite(rmin) ? 0.1 * rmin : 1e-6;
  }
  if (sd_neighbour_init(&s->nb, skin) != 0)
    return SLSDEM_ERR_NOMEM;
#ifdef _OPENMP
  if (pipe->run.threads > 0)
    omp_set_num_threads(pipe->run.threads);
#endif

  s->inst = calloc(pipe->n_modules ? pipe->n_modules : 1, sizeof *s->inst);
  if (!s->inst)
    return SLSDEM_ERR_NOMEM;
  s->n_inst = pipe->n_modules;
  for (size_t k = 0; k < s->n_inst; k++) {
    sd_instance *in = &s->inst[k];
    in->cfg = &pipe->modules[k];
    in->desc = pipe->modules[k].desc;
    in->ctx.sim = s;
    in->ctx.inst = in;
    sd_host_fill(&in->host, &in->ctx);
    in->active = !(in->desc->flags & SLSDEM_MODULE_START_DORMANT);
    in->min_proposal = INFINITY;
    for (size_t f = 0; f < in->desc->n_fields; f++)
      if (in->desc->fields[f].access & (SLSDEM_WRITE | SLSDEM_CREATE)) {
        if (!strcmp(in->desc->fields[f].name, "position"))
          in->writes_position = 1;
        if (!strcmp(in->desc->fields[f].name, "radius"))
          in->writes_radius = 1;
      }
  }
  /* Fields: creators first, then every read or write must have a producer. */
  for (size_t k = 0; k < s->n_inst; k++) {
    sd_instance *in = &s->inst[k];
    if (register_fields(s, &s->particles.set, in, in->desc->fields, in->desc->n_fields, 0) ||
        register_fields(s, &s->pairs.set, in, in->desc->pair_fields, in->desc->n_pair_fields, 1))
      return SLSDEM_ERR_INVALID;
  }
  for (size_t k = 0; k < s->n_inst; k++) {
    sd_instance *in = &s->inst[k];
    if (check_producers(s, &s->particles.set, in, in->desc->fields, in->desc->n_fields, 0) ||
        check_producers(s, &s->pairs.set, in, in->desc->pair_fields, in->desc->n_pair_fields, 1))
      return SLSDEM_ERR_INVALID;
  }
  /* The initial bed. */
  size_t first;
  if (sd_particles_append(&s->particles, pipe->n_bed, &first) != 0)
    return SLSDEM_ERR_NOMEM;
  {
    sd_field *pos = sd_particles_field(&s->particles, "position");
    double *r = sd_particles_field(&s->particles, "radius")->data[0];
    int32_t *m = sd_particles_field(&s->particles, "material")->data[0];
    sd_field *temp = sd_particles_field(&s->particles, "temperature");
    for (size_t i = 0; i < pipe->n_bed; i++) {
      ((double *)pos->data[0])[i] = pipe->bed[i].x;
      ((double *)pos->data[1])[i] = pipe->bed[i].y;
      ((double *)pos->data[2])[i] = pipe->bed[i].z;
      r[i] = pipe->bed[i].radius;
      m[i] = pipe->bed[i].material;
      if (temp)
        ((double *)temp->data[0])[i] = pipe->bed[i].temperature;
    }
  }
  /* Create every instance (parameters were validated), then set up. */
  for (size_t k = 0; k < s->n_inst; k++) {
    sd_instance *in = &s->inst[k];
    if (!in->desc->create)
      continue;
    double w0 = now_seconds();
    s->stage = "create";
    int rc = in->desc->create(&in->host, &in->self);
    in->wall_other += now_seconds() - w0;
    in->created = 1;
    if (rc != 0) {
      if (s->diag->errors == 0 || rc > 0)
        sd_diag_error(
            s->diag, in->cfg->mark, NULL, "check the module's parameters ('slsdem modules NAME')",
            "module %s failed to initialise (%s)", in->desc->name, slsdem_status_name(rc));
      else
        sd_diag_error(s->diag, in->cfg->mark, NULL, NULL, "module %s failed to initialise (%s)",
                      in->desc->name, slsdem_status_name(rc));
      return SLSDEM_ERR_INIT;
    }
  }
  s->t = 0.0;
  int rc = sd_neighbour_build(&s->nb, &s->particles, &pipe->scene, &s->pairs);
  if (rc) {
    sd_diag_error(s->diag, pipe_mark(s), s->nb.why[0] ? s->nb.why : NULL,
                  "a periodic axis must be at least two neighbour cut-offs long",
                  "neighbour search failed (%s)", slsdem_status_name(rc));
    return rc;
  }
  s->neighbour_builds++;
  for (size_t k = 0; k < s->n_inst; k++) {
    sd_instance *in = &s->inst[k];
    if (!in->desc->setup)
      continue;
    double w0 = now_seconds();
    s->stage = "setup";
    rc = in->desc->setup(in->self, &in->host);
    in->wall_other += now_seconds() - w0;
    if (rc != 0) {
      sd_diag_error(s->diag, in->cfg->mark, NULL, NULL, "module %s: setup failed (%s)",
                    in->desc->name, slsdem_status_name(rc));
      return rc < 0 ? rc : SLSDEM_ERR_INIT;
    }
  }
  schedule_initial_events(s);
  return 0;
}

/* ---------- the step ---------- */

static int subscribed(const sd_instance *in, const char *name) {
  for (size_t k = 0; k < in->desc->n_events; k++)
    if (strcmp(in->desc->events[k], name) == 0)
      return 1;
  return 0;
}

/* After a hook of in (its callers clear moved_reported before it): what it
 * said of the rows it moved, for the neighbour list's check
 * (sd_neighbour_moved). A module that may move rows or change radii and said
 * nothing makes the next check read every row. */
static void note_motion(sd_sim *s, sd_instance *in) {
  if (!(in->writes_position || in->writes_radius))
    return;
  if (in->moved_reported)
    sd_neighbour_moved(&s->nb, in->moved_bound);
  else
    sd_neighbour_moved_unknown(&s->nb);
}

static int apply_removals(sd_sim *s) {
  if (!s->pending_removal)
    return 0;
  sd_neighbour_moved_unknown(&s->nb);
  int rc = sd_particles_compact(&s->particles, s->remove_mask);
  free(s->remove_mask);
  s->remove_mask = NULL;
  s->pending_removal = 0;
  return rc;
}

static int neighbour_update(sd_sim *s, int force) {
  if (!force && !sd_neighbour_needs_rebuild(&s->nb, &s->particles))
    return 0;
  double w0 = now_seconds();
  int rc = sd_neighbour_build(&s->nb, &s->particles, &s->pipe->scene, &s->pairs);
  s->wall_neighbour += now_seconds() - w0;
  s->neighbour_builds++;
  if (rc)
    sd_diag_error(s->diag, pipe_mark(s), s->nb.why[0] ? s->nb.why : NULL, NULL,
                  "neighbour rebuild failed at t = %.9g s (%s)", s->t, slsdem_status_name(rc));
  return rc;
}

static int deliver(sd_sim *s, const sd_event *ev) {
  if (!strcmp(ev->name, "output")) {
    if (s->io && s->io->frame) {
      double w0 = now_seconds();
      int rc = s->io->frame(s, s->io_user);
      s->wall_output += now_seconds() - w0;
      if (rc)
        return rc;
    }
    double every = s->pipe->output.frame_every;
    if (ev->index >= 0 && every > 0) {
      double next = (double)(ev->index + 1) * every;
      if (next <= s->pipe->run.end_time * (1 + 1e-12))
        sd_sim_push_event(s, "output", next < s->pipe->run.end_time ? next : s->pipe->run.end_time,
                          ev->index + 1);
    }
  } else if (!strcmp(ev->name, "end")) {
    s->finished = 1;
  } else if (!strcmp(ev->name, "checkpoint")) {
    if (s->io && s->io->checkpoint) {
      double w0 = now_seconds();
      int rc = s->io->checkpoint(s, s->io_user);
      s->wall_output += now_seconds() - w0;
      if (rc)
        return rc;
    }
    /* up to and including the end: a finished run can be extended from it */
    double next = (double)(ev->index + 1) * s->pipe->output.checkpoint_every;
    if (next <= s->pipe->run.end_time * (1 + 1e-12))
      sd_sim_push_event(s, "checkpoint",
                        next < s->pipe->run.end_time ? next : s->pipe->run.end_time, ev->index + 1);
  }
  for (size_t k = 0; k < s->n_inst; k++) {
    sd_instance *in = &s->inst[k];
    if (!in->desc->on_event || !subscribed(in, ev->name))
      continue;
    slsdem_event e = {ev->name, ev->time, ev->index};
    s->current_layer = !strcmp(ev->name, "layer.deposit") ? ev->index : -1;
    double w0 = now_seconds();
    s->stage = ev->name;
    in->moved_reported = 0;
    int rc = in->desc->on_event(in->self, &in->host, &e);
    in->wall_other += now_seconds() - w0;
    note_motion(s, in);
    s->current_layer = -1;
    int rc2 = apply_removals(s);
    if (rc < 0 || rc2) {
      if (rc2 || s->diag->errors == 0)
        sd_diag_error(s->diag, pipe_mark(s), NULL, NULL, "module %s failed on event %s (%s)",
                      in->desc->name, ev->name, slsdem_status_name(rc ? rc : rc2));
      return rc ? rc : rc2;
    }
  }
  return 0;
}

/* Due events: those at or before now (within dt_min/2, so that events closer
 * than the smallest allowed step are merged instead of forcing one). */
static int deliver_due(sd_sim *s) {
  for (int rounds = 0; rounds < 1000000; rounds++) {
    /* and within a few rounding errors of the event's time, for sums of steps */
    double tol = s->n_events
                     ? fmax(0.5 * s->pipe->run.dt_min, 8 * DBL_EPSILON * fabs(s->events[0].time))
                     : 0.0;
    sd_event ev;
    if (s->n_raised > 0) {
      ev = s->raised[0];
      memmove(s->raised, s->raised + 1, (s->n_raised - 1) * sizeof *s->raised);
      s->n_raised--;
    } else if (s->n_events > 0 && s->events[0].time <= s->t + tol) {
      ev = pop_event(s);
      /* land on it: sums of steps can end a rounding error short of an event */
      if (ev.time > s->t)
        s->t = ev.time;
    } else {
      return 0;
    }
    int rc = deliver(s, &ev);
    free(ev.name);
    if (rc)
      return rc;
  }
  sd_diag_error(s->diag, pipe_mark(s), NULL, "a module raises events in a loop",
                "more than a million events at t = %.9g s", s->t);
  return SLSDEM_ERR_INTERNAL;
}

/* The state saved before a step that may be retried. It lives as long as the
 * simulation and its buffers are reused from step to step. */
typedef struct snapshot {
  sd_field_set particles, pairs;
  slsdem_pair *list;
  int64_t *gid_lo, *gid_hi;
  size_t cap_pairs;
  double *ledger_value, *ledger_var;
  size_t cap_ledger, n_ledger, n_series, n_raised;
} snapshot;

static void snapshot_free(snapshot *sn) {
  if (!sn)
    return;
  sd_field_set_free(&sn->particles);
  sd_field_set_free(&sn->pairs);
  free(sn->list);
  free(sn->gid_lo);
  free(sn->gid_hi);
  free(sn->ledger_value);
  free(sn->ledger_var);
  free(sn);
}

/* Grows a pair-key buffer triple to hold n pairs. */
static int pair_buffers(slsdem_pair **list, int64_t **lo, int64_t **hi, size_t *cap, size_t n) {
  if (n <= *cap)
    return 0;
  slsdem_pair *l = realloc(*list, n * sizeof *l);
  if (l)
    *list = l;
  int64_t *a = realloc(*lo, n * sizeof *a);
  if (a)
    *lo = a;
  int64_t *b = realloc(*hi, n * sizeof *b);
  if (b)
    *hi = b;
  if (!l || !a || !b)
    return SLSDEM_ERR_NOMEM;
  *cap = n;
  return 0;
}

static int snapshot_take(sd_sim *s) {
  if (!s->snapshot && !(s->snapshot = calloc(1, sizeof(snapshot))))
    return SLSDEM_ERR_NOMEM;
  snapshot *sn = s->snapshot;
  size_t np = s->pairs.set.n;
  if (sd_field_set_assign(&sn->particles, &s->particles.set) ||
      sd_field_set_assign(&sn->pairs, &s->pairs.set) ||
      pair_buffers(&sn->list, &sn->gid_lo, &sn->gid_hi, &sn->cap_pairs, np))
    return SLSDEM_ERR_NOMEM;
  if (np) {
    memcpy(sn->list, s->pairs.list, np * sizeof *sn->list);
    memcpy(sn->gid_lo, s->pairs.gid_lo, np * sizeof(int64_t));
    memcpy(sn->gid_hi, s->pairs.gid_hi, np * sizeof(int64_t));
  }
  if (s->n_ledger > sn->cap_ledger) {
    double *v = realloc(sn->ledger_value, s->n_ledger * sizeof *v);
    if (v)
      sn->ledger_value = v;
    double *w = realloc(sn->ledger_var, s->n_ledger * sizeof *w);
    if (w)
      sn->ledger_var = w;
    if (!v || !w)
      return SLSDEM_ERR_NOMEM;
    sn->cap_ledger = s->n_ledger;
  }
  for (size_t k = 0; k < s->n_ledger; k++) {
    sn->ledger_value[k] = s->ledger[k].value;
    sn->ledger_var[k] = s->ledger[k].variance;
  }
  sn->n_ledger = s->n_ledger;
  sn->n_series = s->n_series;
  sn->n_raised = s->n_raised;
  return sd_sim_save_state(s);
}

static int snapshot_restore(sd_sim *s) {
  snapshot *sn = s->snapshot;
  size_t np = sn->pairs.n;
  if (sd_field_set_assign(&s->particles.set, &sn->particles) ||
      sd_field_set_assign(&s->pairs.set, &sn->pairs) ||
      pair_buffers(&s->pairs.list, &s->pairs.gid_lo, &s->pairs.gid_hi, &s->pairs.cap_list, np))
    return SLSDEM_ERR_NOMEM;
  if (np) {
    memcpy(s->pairs.list, sn->list, np * sizeof *sn->list);
    memcpy(s->pairs.gid_lo, sn->gid_lo, np * sizeof(int64_t));
    memcpy(s->pairs.gid_hi, sn->gid_hi, np * sizeof(int64_t));
  }
  for (size_t k = 0; k < s->n_ledger; k++) {
    s->ledger[k].value = k < sn->n_ledger ? sn->ledger_value[k] : 0.0;
    s->ledger[k].variance = k < sn->n_ledger ? sn->ledger_var[k] : 0.0;
  }
  series_clear(s, sn->n_series);
  while (s->n_raised > sn->n_raised)
    free(s->raised[--s->n_raised].name);
  free(s->remove_mask);
  s->remove_mask = NULL;
  s->pending_removal = 0;
  double t = s->t;
  int64_t step = s->step;
  int rc = sd_sim_load_state(s);
  s->t = t;
  s->step = step;
  if (rc)
    return rc;
  return neighbour_update(s, 1);
}

static int run_hook(sd_sim *s, sd_instance *in, int phase, double t, double dt, int sub, int nsub) {
  slsdem_step st = {t, dt, s->step, sub, nsub, phase};
  double w0 = now_seconds();
  in->moved_reported = 0;
  int rc = in->desc->phase[phase](in->self, &in->host, &st);
  in->wall_phase[phase] += now_seconds() - w0;
  note_motion(s, in);
  in->calls++;
  int rc2 = apply_removals(s);
  if (rc2)
    return rc2;
  return rc;
}

/* 1 if some module of the pipeline creates or writes the field: only those
 * can become non-finite during a step. */
static int written_by_a_module(const sd_sim *s, const char *name) {
  for (size_t k = 0; k < s->n_inst; k++) {
    const slsdem_module_descriptor *d = s->inst[k].desc;
    for (size_t f = 0; f < d->n_fields; f++)
      if ((d->fields[f].access & (SLSDEM_WRITE | SLSDEM_CREATE)) &&
          !strcmp(d->fields[f].name, name))
        return 1;
  }
  return 0;
}

static int check_finite(sd_sim *s) {
  for (size_t k = 0; k < s->particles.set.n_fields; k++) {
    const sd_field *f = &s->particles.set.fields[k];
    if (f->type != SLSDEM_FIELD_REAL || !written_by_a_module(s, f->name))
      continue;
    for (int c = 0; c < f->components; c++) {
      const double *d = f->data[c];
      for (size_t i = 0; i < s->particles.set.n; i++)
        if (!isfinite(d[i])) {
          const int64_t *id = sd_particles_field(&s->particles, "id")->data[0];
          sd_diag_error(s->diag, pipe_mark(s), NULL,
                        "reduce run.dt_max, or check the module's parameters and the materials",
                        "non-finite value %g in field '%s' (component %d, created by %s) of "
                        "particle id %lld after step %lld (t = %.9g s)",
                        d[i], f->name, c, f->creator, (long long)id[i], (long long)s->step, s->t);
          return SLSDEM_ERR_NUMERIC;
        }
    }
  }
  return 0;
}

/* Sub-steps of an ADAPTIVE_SUBSTEPS module over [t, t + dt]: before each
 * sub-step after the first the module proposes again, and the rest of the
 * macro step is split evenly over ceil(rest / proposal) sub-steps, so the
 * last one lands on t + dt and none exceeds its proposal. step.nsub is the
 * count expected at that sub-step (the last sub-step has substep == nsub - 1). */
static int run_adaptive_substeps(sd_sim *s, sd_instance *in, int phase, double t, double dt,
                                 double p) {
  const double end = t + dt;
  double tau = t;
  int rc = 0;
  for (long j = 0;; j++) {
    if (j > 0) {
      if (in->writes_position && (rc = neighbour_update(s, 0)) != 0)
        return rc;
      double w0 = now_seconds();
      p = in->desc->propose_dt(in->self, &in->host, tau);
      in->wall_other += now_seconds() - w0;
      if (!(p > 0)) {
        sd_diag_error(s->diag, pipe_mark(s), NULL,
                      "the module must propose a positive step (INFINITY for no limit)",
                      "module %s proposed step %g s at t = %.9g s", in->desc->name, p, tau);
        return SLSDEM_ERR_INVALID;
      }
      if (p < in->min_proposal)
        in->min_proposal = p;
    }
    double rest = end - tau;
    double left = 1.0;
    if (isfinite(p) && p > 0) {
      left = ceil(rest / p * (1.0 - 1e-12));
      if (left < 1.0)
        left = 1.0;
      if (left > 2e9 || j > 2000000000L) {
        sd_diag_error(s->diag, pipe_mark(s), NULL, "reduce run.dt_max",
                      "module %s needs %.3g sub-steps in one macro step", in->desc->name,
                      left + (double)j);
        return SLSDEM_ERR_INVALID;
      }
    }
    int last = left <= 1.0;
    double sub = last ? rest : rest / left;
    if (isfinite(p) && sub / p > in->max_subdt_over_proposal)
      in->max_subdt_over_proposal = sub / p;
    rc = run_hook(s, in, phase, tau, sub, (int)j, (int)(j + (long)left));
    in->substeps++;
    if (rc != 0 || last)
      return rc;
    tau += sub;
  }
}

/* Runs every phase once for the macro step [t, t + dt]. At a sync point (the
 * step ends on a scheduled event) SLOW modules are brought up to date. */
static int run_phases(sd_sim *s, double dt, const double *proposal, int sync) {
  double t = s->t;
  s->t_end_step = t + dt;
  for (int phase = 0; phase < SLSDEM_PHASE_COUNT; phase++) {
    s->current_phase = phase;
    for (size_t k = 0; k < s->n_inst; k++) {
      sd_instance *in = &s->inst[k];
      if (!in->active || !in->desc->phase[phase])
        continue;
      int rc = 0;
      if (in->desc->rate == SLSDEM_RATE_SUBCYCLE &&
          (in->desc->flags & SLSDEM_MODULE_ADAPTIVE_SUBSTEPS)) {
        rc = run_adaptive_substeps(s, in, phase, t, dt, proposal[k]);
      } else if (in->desc->rate == SLSDEM_RATE_SUBCYCLE) {
        double p = proposal[k];
        int n = 1;
        if (isfinite(p) && p > 0) {
          double ratio = dt / p;
          n = (int)ceil(ratio * (1.0 - 1e-12));
          if (n < 1)
            n = 1;
          if (ratio > 2e9) {
            sd_diag_error(s->diag, pipe_mark(s), NULL, "reduce run.dt_max",
                          "module %s needs %.3g sub-steps in one macro step", in->desc->name,
                          ratio);
            return SLSDEM_ERR_INVALID;
          }
        }
        double sub = dt / n;
        if (isfinite(p) && sub / p > in->max_subdt_over_proposal)
          in->max_subdt_over_proposal = sub / p;
        for (int j = 0; j < n && rc == 0; j++) {
          if (j > 0 && in->writes_position && (rc = neighbour_update(s, 0)) != 0)
            break;
          rc = run_hook(s, in, phase, t + j * sub, sub, j, n);
          in->substeps++;
        }
      } else if (in->desc->rate == SLSDEM_RATE_SLOW) {
        double elapsed = in->slow_elapsed + dt;
        if (sync || elapsed >= in->slow_budget * (1.0 - 1e-12)) {
          if (in->slow_budget > 0 && elapsed / in->slow_budget > in->max_subdt_over_proposal)
            in->max_subdt_over_proposal = elapsed / in->slow_budget;
          rc = run_hook(s, in, phase, t + dt - elapsed, elapsed, 0, 1);
        }
      } else {
        if (isfinite(proposal[k]) && dt / proposal[k] > in->max_subdt_over_proposal)
          in->max_subdt_over_proposal = dt / proposal[k];
        rc = run_hook(s, in, phase, t, dt, 0, 1);
      }
      if (rc != 0) {
        if (s->diag->errors == 0 || rc < 0)
          if (s->diag->errors == 0)
            sd_diag_error(s->diag, pipe_mark(s), NULL, NULL,
                          "module %s, %s, step %lld, t = %.9g s: returned %s", in->desc->name,
                          sd_phase_name(phase), (long long)s->step, s->t, slsdem_status_name(rc));
        s->current_phase = -1;
        return rc;
      }
    }
  }
  s->current_phase = -1;
  /* SLOW budgets: a module that ran starts a new interval. */
  for (size_t k = 0; k < s->n_inst; k++) {
    sd_instance *in = &s->inst[k];
    if (!in->active || in->desc->rate != SLSDEM_RATE_SLOW)
      continue;
    in->slow_elapsed += dt;
    if (sync || in->slow_elapsed >= in->slow_budget * (1.0 - 1e-12)) {
      in->slow_elapsed = 0;
      in->slow_budget = 0;
    }
  }
  return 0;
}

static int any_retry_module(const sd_sim *s) {
  for (size_t k = 0; k < s->n_inst; k++)
    if (s->inst[k].active && (s->inst[k].desc->flags & SLSDEM_MODULE_MAY_RETRY))
      return 1;
  return 0;
}

/* Rows in the cell order of the last neighbour build, at the start of a macro
 * step while some active module moves particles: pairs of neighbours then
 * sit close in memory (a poured bed starts in random order and its pair loop
 * would miss the cache on every partner). Rows may change at neighbour
 * rebuilds (host.h), and between macro steps no module holds a row; the
 * permutation depends only on the rows and positions, so a restarted run
 * sorts as the continuous one did. Pair fields follow their pairs by global
 * id through the rebuild that follows. */
static int sort_rows(sd_sim *s) {
  size_t n = s->particles.set.n;
  int moving = 0;
  for (size_t k = 0; k < s->n_inst; k++)
    moving |= s->inst[k].active && s->inst[k].writes_position;
  if (!moving || n < 2 || s->nb.builds == 0 || s->nb.n0 != n)
    return 0;
  int identity = 1;
  for (size_t k = 0; k < n && identity; k++)
    identity = s->nb.srow[k] == (int64_t)k;
  if (identity)
    return 0;
  size_t *perm = malloc(n * sizeof *perm);
  if (!perm)
    return SLSDEM_ERR_NOMEM;
  for (size_t k = 0; k < n; k++)
    perm[k] = (size_t)s->nb.srow[k];
  double w0 = now_seconds();
  int rc = sd_field_set_permute(&s->particles.set, perm, n);
  s->wall_neighbour += now_seconds() - w0;
  free(perm);
  if (rc)
    return rc;
  return neighbour_update(s, 1);
}

int sd_sim_step(sd_sim *s) {
  const sd_run_cfg *run = &s->pipe->run;
  int rc = deliver_due(s);
  if (rc)
    return rc;
  if (s->t >= run->end_time || s->finished) {
    s->finished = 1;
    return 0;
  }
  if ((rc = neighbour_update(s, 0)) != 0 || (rc = sort_rows(s)) != 0)
    return rc;

  /* Step selection. */
  double dt = run->dt_max > 0 ? run->dt_max : INFINITY;
  double t_next = s->n_events ? s->events[0].time : run->end_time;
  if (t_next - s->t < dt)
    dt = t_next - s->t;
  double *proposal = calloc(s->n_inst ? s->n_inst : 1, sizeof *proposal);
  if (!proposal)
    return SLSDEM_ERR_NOMEM;
  for (size_t k = 0; k < s->n_inst; k++) {
    sd_instance *in = &s->inst[k];
    proposal[k] = INFINITY;
    if (!in->active)
      continue;
    if (in->desc->rate == SLSDEM_RATE_SLOW) {
      if (in->slow_budget <= 0) {
        double w0 = now_seconds();
        in->slow_budget =
            in->desc->propose_dt ? in->desc->propose_dt(in->self, &in->host, s->t) : INFINITY;
        in->wall_other += now_seconds() - w0;
        in->slow_elapsed = 0;
        if (!(in->slow_budget > 0)) {
          sd_diag_error(s->diag, pipe_mark(s), NULL, "the module must propose a positive step",
                        "module %s proposed step %g s at t = %.9g s", in->desc->name,
                        in->slow_budget, s->t);
          free(proposal);
          return SLSDEM_ERR_INVALID;
        }
      }
      proposal[k] = in->slow_budget;
      if (in->slow_budget - in->slow_elapsed < dt)
        dt = in->slow_budget - in->slow_elapsed;
      continue;
    }
    if (!in->desc->propose_dt)
      continue;
    double w0 = now_seconds();
    double p = in->desc->propose_dt(in->self, &in->host, s->t);
    in->wall_other += now_seconds() - w0;
    if (!(p > 0)) { /* also catches NaN */
      sd_diag_error(s->diag, pipe_mark(s), NULL,
                    "the module must propose a positive step (INFINITY for no limit)",
                    "module %s proposed step %g s at t = %.9g s", in->desc->name, p, s->t);
      free(proposal);
      return SLSDEM_ERR_INVALID;
    }
    proposal[k] = p;
    if (p < in->min_proposal)
      in->min_proposal = p;
    if (in->desc->rate == SLSDEM_RATE_MACRO && p < dt)
      dt = p;
  }
  if (!isfinite(dt)) {
    free(proposal);
    sd_diag_error(s->diag, pipe_mark(s), NULL, "set run.end_time", "the clock has no end");
    return SLSDEM_ERR_INVALID;
  }

  /* Take the step, retrying with a halved dt on recoverable errors. */
  int snap = run->max_retries > 0 && any_retry_module(s);
  if (snap && (rc = snapshot_take(s)) != 0) {
    free(proposal);
    return rc;
  }
  for (int attempt = 0;; attempt++) {
    if (dt < run->dt_min) {
      sd_diag_error(s->diag, pipe_mark(s), NULL,
                    "lower run.dt_min, or check why the modules need so small a step",
                    "step %.3g s at t = %.9g s is below run.dt_min = %.3g s", dt, s->t,
                    run->dt_min);
      rc = SLSDEM_ERR_INVALID;
      break;
    }
    for (size_t k = 0; k < s->particles.set.n_fields; k++) {
      sd_field *f = &s->particles.set.fields[k];
      if ((f->flags & SLSDEM_FIELD_ZERO_EACH_STEP) && f->type == SLSDEM_FIELD_REAL)
        for (int c = 0; c < f->components; c++)
          memset(f->data[c], 0, s->particles.set.n * sizeof(double));
    }
    rc = run_phases(s, dt, proposal, dt == t_next - s->t);
    if (rc <= 0 || !snap || attempt >= run->max_retries)
      break;
    /* Recoverable: restore, halve, retry. The message is kept as a note. */
    s->retries++;
    s->rejected_steps++;
    sd_diag_free(s->diag);
    if ((rc = snapshot_restore(s)) != 0)
      break;
    dt *= 0.5;
  }
  if (rc > 0) {
    sd_diag_error(s->diag, pipe_mark(s), NULL,
                  "raise run.max_retries or lower run.dt_max; set the module's flags to "
                  "SLSDEM_MODULE_MAY_RETRY if it may ask for retries",
                  "a recoverable error persisted after %d retries at t = %.9g s",
                  snap ? run->max_retries : 0, s->t);
  }
  free(proposal);
  if (rc)
    return rc < 0 ? rc : SLSDEM_ERR_INVALID;
  if (run->check_finite && (rc = check_finite(s)) != 0)
    return rc;
  s->t = (dt == t_next - s->t) ? t_next : s->t + dt;
  s->last_dt = dt;
  s->step++;
  if (s->io && s->io->series && s->n_series) {
    if ((rc = s->io->series(s, s->io_user)) != 0)
      return rc;
  }
  series_clear(s, 0);
  return 0;
}

int sd_sim_finish(sd_sim *s) {
  int rc = 0;
  s->stage = "finish";
  for (size_t k = 0; k < s->n_inst && rc == 0; k++) {
    sd_instance *in = &s->inst[k];
    if (in->desc->finish && (rc = in->desc->finish(in->self, &in->host)) != 0)
      sd_diag_error(s->diag, pipe_mark(s), NULL, NULL, "module %s: finish failed (%s)",
                    in->desc->name, slsdem_status_name(rc));
  }
  s->stage = NULL;
  return rc;
}

int sd_sim_run(sd_sim *s) {
  double w0 = now_seconds();
  int rc = 0;
  while (!s->finished && !s->interrupted)
    if ((rc = sd_sim_step(s)) != 0)
      break;
  if (rc == 0 && s->finished)
    rc = sd_sim_finish(s);
  s->wall_total += now_seconds() - w0;
  return rc;
}

sd_instance *sd_sim_instance(sd_sim *s, const char *name) {
  for (size_t k = 0; k < s->n_inst; k++)
    if (strcmp(s->inst[k].desc->name, name) == 0)
      return &s->inst[k];
  return NULL;
}

void sd_sim_free(sd_sim *s) {
  for (size_t k = 0; k < s->n_inst; k++)
    if (s->inst[k].created && s->inst[k].desc->destroy)
      s->inst[k].desc->destroy(s->inst[k].self);
  free(s->inst);
  while (s->n_events > 0) {
    sd_event e = pop_event(s);
    free(e.name);
  }
  free(s->events);
  while (s->n_raised > 0)
    free(s->raised[--s->n_raised].name);
  free(s->raised);
  for (size_t k = 0; k < s->n_ledger; k++)
    free(s->ledger[k].name);
  free(s->ledger);
  for (size_t k = 0; k < s->n_metrics; k++) {
    free(s->metrics[k].name);
    free(s->metrics[k].unit);
  }
  free(s->metrics);
  series_clear(s, 0);
  free(s->series);
  for (size_t k = 0; k < s->n_removals; k++)
    free(s->removals[k].reason);
  free(s->removals);
  free(s->remove_mask);
  blobs_clear(s);
  snapshot_free(s->snapshot);
  sd_pairs_free(&s->pairs);
  sd_neighbour_free(&s->nb);
  sd_particles_free(&s->particles);
  memset(s, 0, sizeof *s);
}
