/* The host API table: what a module instance may ask of the core. */
#include "host_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

static const sd_param_value *find_param(slsdem_host_ctx *ctx, const char *name) {
  const sd_module_cfg *cfg = ctx->inst->cfg;
  for (size_t k = 0; k < cfg->n_params; k++)
    if (strcmp(cfg->params[k].name, name) == 0)
      return &cfg->params[k];
  fprintf(stderr, "slsdem: module %s asked for undeclared parameter '%s'\n", ctx->inst->desc->name,
          name);
  return NULL;
}

static double h_param_real(slsdem_host_ctx *ctx, const char *name) {
  const sd_param_value *v = find_param(ctx, name);
  return v ? v->real : NAN;
}
static int64_t h_param_int(slsdem_host_ctx *ctx, const char *name) {
  const sd_param_value *v = find_param(ctx, name);
  return v ? v->integer : 0;
}
static int h_param_bool(slsdem_host_ctx *ctx, const char *name) {
  const sd_param_value *v = find_param(ctx, name);
  return v ? v->integer != 0 : 0;
}
static const char *h_param_string(slsdem_host_ctx *ctx, const char *name) {
  const sd_param_value *v = find_param(ctx, name);
  return v ? v->text : NULL;
}
static int h_param_given(slsdem_host_ctx *ctx, const char *name) {
  const sd_param_value *v = find_param(ctx, name);
  return v ? v->given : 0;
}

static const slsdem_scene *h_scene(slsdem_host_ctx *ctx) { return &ctx->sim->pipe->scene; }
static int32_t h_material_count(slsdem_host_ctx *ctx) {
  return (int32_t)ctx->sim->pipe->n_materials;
}
static const char *h_material_name(slsdem_host_ctx *ctx, int32_t m) {
  const sd_pipeline *p = ctx->sim->pipe;
  return m >= 0 && (size_t)m < p->n_materials ? p->materials[m].name : NULL;
}
static double h_material_real(slsdem_host_ctx *ctx, int32_t m, const char *prop) {
  const sd_pipeline *p = ctx->sim->pipe;
  if (m < 0 || (size_t)m >= p->n_materials)
    return NAN;
  const slsdem_module_descriptor *d = ctx->inst->desc;
  int declared = 0;
  for (size_t k = 0; k < d->n_material_props; k++)
    if (strcmp(d->material_props[k].name, prop) == 0)
      declared = 1;
  if (!declared)
    return NAN;
  const sd_material *mat = &p->materials[m];
  for (size_t k = 0; k < mat->n; k++)
    if (strcmp(mat->keys[k], prop) == 0)
      return mat->values[k];
  /* The loader fills declared defaults into the material; absent means unset. */
  for (size_t k = 0; k < d->n_material_props; k++)
    if (strcmp(d->material_props[k].name, prop) == 0 && d->material_props[k].default_value)
      return strtod(d->material_props[k].default_value, NULL);
  return NAN;
}

void sd_beam_at(const sd_pipeline *p, double t, slsdem_beam *b) {
  memset(b, 0, sizeof *b);
  b->w = p->laser.w;
  b->wavelength = p->laser.wavelength;
  const sd_scan_vector *v = p->laser.vectors;
  size_t lo = 0, hi = p->laser.n_vectors;
  /* vectors are sorted and disjoint: find the one with t0 <= t < t1 */
  while (lo < hi) {
    size_t mid = (lo + hi) / 2;
    if (v[mid].t1 <= t)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo < p->laser.n_vectors && v[lo].t0 <= t && t < v[lo].t1) {
    const sd_scan_vector *s = &v[lo];
    double dur = s->t1 - s->t0, f = dur > 0 ? (t - s->t0) / dur : 0.0;
    b->on = s->power > 0;
    b->power = s->power;
    b->x = s->x0 + f * (s->x1 - s->x0);
    b->y = s->y0 + f * (s->y1 - s->y0);
    b->vx = dur > 0 ? (s->x1 - s->x0) / dur : 0.0;
    b->vy = dur > 0 ? (s->y1 - s->y0) / dur : 0.0;
  } else if (lo > 0) {
    b->x = v[lo - 1].x1;
    b->y = v[lo - 1].y1;
  }
}

static void h_beam(slsdem_host_ctx *ctx, double t, slsdem_beam *out) {
  sd_beam_at(ctx->sim->pipe, t, out);
}
static int64_t h_layer_count(slsdem_host_ctx *ctx) { return (int64_t)ctx->sim->pipe->n_layers; }
static int h_layer(slsdem_host_ctx *ctx, int64_t k, slsdem_layer *out) {
  const sd_pipeline *p = ctx->sim->pipe;
  if (k < 0 || (size_t)k >= p->n_layers)
    return SLSDEM_ERR_INVALID;
  const sd_layer_cfg *l = &p->layers[k];
  out->time = l->time;
  out->thickness = l->thickness;
  out->count = l->count;
  out->material = l->material;
  out->temperature = l->temperature;
  return 0;
}

static slsdem_index h_particle_count(slsdem_host_ctx *ctx) {
  return (slsdem_index)ctx->sim->particles.set.n;
}

static int is_core_field(const char *name) {
  return !strcmp(name, "id") || !strcmp(name, "position") || !strcmp(name, "radius") ||
         !strcmp(name, "material");
}

static int declared(const slsdem_field_spec *specs, size_t n, const char *name) {
  for (size_t k = 0; k < n; k++)
    if (strcmp(specs[k].name, name) == 0)
      return 1;
  return 0;
}

static void *field_view(slsdem_host_ctx *ctx, const sd_field_set *set, const char *name, int c,
                        slsdem_field_type type, int pair) {
  const slsdem_module_descriptor *d = ctx->inst->desc;
  if (!(pair ? declared(d->pair_fields, d->n_pair_fields, name)
             : (is_core_field(name) || declared(d->fields, d->n_fields, name))))
    return NULL;
  sd_field *f = sd_field_set_find(set, name);
  if (!f || f->type != type || c < 0 || c >= f->components)
    return NULL;
  return f->data[c];
}

static slsdem_real *h_field_real(slsdem_host_ctx *ctx, const char *name, int c) {
  return field_view(ctx, &ctx->sim->particles.set, name, c, SLSDEM_FIELD_REAL, 0);
}
static int32_t *h_field_int32(slsdem_host_ctx *ctx, const char *name, int c) {
  return field_view(ctx, &ctx->sim->particles.set, name, c, SLSDEM_FIELD_INT32, 0);
}
static int64_t *h_field_int64(slsdem_host_ctx *ctx, const char *name, int c) {
  return field_view(ctx, &ctx->sim->particles.set, name, c, SLSDEM_FIELD_INT64, 0);
}

static int h_add_particles(slsdem_host_ctx *ctx, slsdem_index n, const double *xyz,
                           const double *radius, const int32_t *material, slsdem_index *first) {
  sd_sim *s = ctx->sim;
  if (n < 0 || s->pending_removal)
    return SLSDEM_ERR_INVALID;
  size_t f0;
  if (sd_particles_append(&s->particles, (size_t)n, &f0) != 0)
    return SLSDEM_ERR_NOMEM;
  sd_neighbour_moved_unknown(&s->nb);
  sd_field *pos = sd_particles_field(&s->particles, "position");
  double *x = pos->data[0], *y = pos->data[1], *z = pos->data[2];
  double *r = sd_particles_field(&s->particles, "radius")->data[0];
  int32_t *m = sd_particles_field(&s->particles, "material")->data[0];
  sd_field *temp = sd_particles_field(&s->particles, "temperature");
  /* new powder: the layer's temperature while a layer is deposited, else the bed's */
  const sd_pipeline *p = s->pipe;
  double t_new = s->current_layer >= 0 && (size_t)s->current_layer < p->n_layers
                     ? p->layers[s->current_layer].temperature
                 : p->initial_temperature > 0 ? p->initial_temperature
                                              : p->scene.ambient_temperature;
  for (slsdem_index k = 0; k < n; k++) {
    size_t i = f0 + (size_t)k;
    x[i] = xyz[3 * k];
    y[i] = xyz[3 * k + 1];
    z[i] = xyz[3 * k + 2];
    r[i] = radius[k];
    m[i] = material ? material[k] : 0;
    if (temp)
      ((double *)temp->data[0])[i] = t_new;
  }
  if (first)
    *first = (slsdem_index)f0;
  return 0;
}

static int h_remove_particles(slsdem_host_ctx *ctx, slsdem_index n, const slsdem_index *rows,
                              const char *reason) {
  sd_sim *s = ctx->sim;
  size_t np = s->particles.set.n;
  if (!s->remove_mask) {
    s->remove_mask = calloc(np ? np : 1, 1);
    if (!s->remove_mask)
      return SLSDEM_ERR_NOMEM;
  }
  int64_t counted = 0;
  for (slsdem_index k = 0; k < n; k++) {
    if (rows[k] < 0 || (size_t)rows[k] >= np)
      return SLSDEM_ERR_INVALID;
    if (!s->remove_mask[rows[k]]) {
      s->remove_mask[rows[k]] = 1;
      counted++;
    }
  }
  s->pending_removal = 1;
  const char *why = reason && *reason ? reason : "unspecified";
  for (size_t k = 0; k < s->n_removals; k++)
    if (strcmp(s->removals[k].reason, why) == 0) {
      s->removals[k].count += counted;
      return 0;
    }
  sd_removal_count *rc = realloc(s->removals, (s->n_removals + 1) * sizeof *rc);
  if (!rc)
    return SLSDEM_ERR_NOMEM;
  s->removals = rc;
  rc[s->n_removals].reason = strdup(why);
  rc[s->n_removals].count = counted;
  s->n_removals++;
  return 0;
}

static const slsdem_pair *h_pairs(slsdem_host_ctx *ctx, slsdem_index *n) {
  *n = (slsdem_index)ctx->sim->pairs.set.n;
  return ctx->sim->pairs.list;
}
static slsdem_real *h_pair_real(slsdem_host_ctx *ctx, const char *name, int c) {
  return field_view(ctx, &ctx->sim->pairs.set, name, c, SLSDEM_FIELD_REAL, 1);
}
static void h_request_reach(slsdem_host_ctx *ctx, double gap) {
  if (gap > ctx->sim->nb.reach && isfinite(gap))
    ctx->sim->nb.reach = gap;
}
static void h_separation(slsdem_host_ctx *ctx, slsdem_index i, slsdem_index j, double d[3]) {
  const sd_sim *s = ctx->sim;
  const slsdem_scene *sc = &s->pipe->scene;
  const sd_field *pos = sd_particles_field(&s->particles, "position");
  for (int a = 0; a < 3; a++) {
    const double *x = pos->data[a];
    d[a] = slsdem_min_image(x[j] - x[i], sc->hi[a] - sc->lo[a],
                            sc->boundary[a] == SLSDEM_BOUNDARY_PERIODIC);
  }
}

static double h_time(slsdem_host_ctx *ctx) { return ctx->sim->t; }
static void h_set_active(slsdem_host_ctx *ctx, int active) {
  sd_instance *in = ctx->inst;
  if (active && !in->active) {
    in->slow_budget = 0; /* re-proposed before the next step */
    in->slow_elapsed = 0;
  }
  in->active = active != 0;
}
static int h_schedule_event(slsdem_host_ctx *ctx, const char *name, double t, int64_t index) {
  if (!name || !isfinite(t) || t < ctx->sim->t)
    return SLSDEM_ERR_INVALID;
  return sd_sim_push_event(ctx->sim, name, t, index);
}
static int h_raise_event(slsdem_host_ctx *ctx, const char *name, int64_t index) {
  return name ? sd_sim_raise(ctx->sim, name, index) : SLSDEM_ERR_INVALID;
}

static void h_ledger_add(slsdem_host_ctx *ctx, const char *term, double joules, double variance) {
  char name[256];
  snprintf(name, sizeof name, "%s.%s", ctx->inst->desc->name, term);
  sd_sim_ledger_add(ctx->sim, name, joules, variance);
}
static void h_metric_set(slsdem_host_ctx *ctx, const char *name, double value, const char *unit) {
  char full[256];
  snprintf(full, sizeof full, "%s.%s", ctx->inst->desc->name, name);
  sd_sim_metric_set(ctx->sim, full, value, unit);
}
static void h_series_add(slsdem_host_ctx *ctx, const char *name, double value, const char *unit) {
  char full[256];
  snprintf(full, sizeof full, "%s.%s", ctx->inst->desc->name, name);
  sd_sim_series_add(ctx->sim, full, value, unit);
}
static void h_report(slsdem_host_ctx *ctx, int code, const char *message, const char *detail,
                     const char *hint) {
  sd_sim *s = ctx->sim;
  sd_mark none = {s->pipe->path, 0, 0};
  sd_diag_error(s->diag, none, detail, hint, "module %s, %s, step %lld, t = %.9g s: %s (%s)",
                ctx->inst->desc->name,
                s->current_phase >= 0 ? sd_phase_name(s->current_phase)
                                      : (s->stage ? s->stage : "clock"),
                (long long)s->step, s->t, message ? message : "error", slsdem_status_name(code));
}
static void h_log(slsdem_host_ctx *ctx, int level, const char *message) {
  if (ctx->sim->quiet && level < SLSDEM_LOG_WARN)
    return;
  static const char *names[] = {"debug", "info", "warning"};
  fprintf(stderr, "slsdem: %s: %s: %s\n", ctx->inst->desc->name,
          names[level < 0   ? 0
                : level > 2 ? 2
                            : level],
          message);
}
static int h_state_write(slsdem_host_ctx *ctx, const char *key, const void *data, size_t bytes) {
  if (!ctx->in_state_io)
    return SLSDEM_ERR_INVALID;
  return sd_sim_blob_put(ctx->sim, ctx->inst->desc->name, key, data, bytes);
}
static int h_state_read(slsdem_host_ctx *ctx, const char *key, void *data, size_t bytes) {
  if (!ctx->in_state_io)
    return SLSDEM_ERR_INVALID;
  return sd_sim_blob_get(ctx->sim, ctx->inst->desc->name, key, data, bytes);
}

static int h_thread_count(slsdem_host_ctx *ctx) {
  int n = ctx->sim->pipe->run.threads;
#ifdef _OPENMP
  if (n <= 0)
    n = omp_get_max_threads();
#endif
  return n > 0 ? n : 1;
}

static int64_t h_neighbour_builds(slsdem_host_ctx *ctx, double *skin) {
  if (skin)
    *skin = ctx->sim->nb.skin;
  return (int64_t)ctx->sim->neighbour_builds;
}

static void h_moved_at_most(slsdem_host_ctx *ctx, double distance) {
  ctx->inst->moved_bound = distance;
  ctx->inst->moved_reported = 1;
}

void sd_host_fill(slsdem_host *h, slsdem_host_ctx *ctx) {
  memset(h, 0, sizeof *h);
  h->size = sizeof *h;
  h->abi_minor = SLSDEM_ABI_MINOR;
  h->ctx = ctx;
  h->param_real = h_param_real;
  h->param_int = h_param_int;
  h->param_bool = h_param_bool;
  h->param_string = h_param_string;
  h->param_given = h_param_given;
  h->scene = h_scene;
  h->material_count = h_material_count;
  h->material_name = h_material_name;
  h->material_real = h_material_real;
  h->beam = h_beam;
  h->layer_count = h_layer_count;
  h->layer = h_layer;
  h->particle_count = h_particle_count;
  h->field_real = h_field_real;
  h->field_int32 = h_field_int32;
  h->field_int64 = h_field_int64;
  h->add_particles = h_add_particles;
  h->remove_particles = h_remove_particles;
  h->pairs = h_pairs;
  h->pair_real = h_pair_real;
  h->request_reach = h_request_reach;
  h->separation = h_separation;
  h->time = h_time;
  h->set_active = h_set_active;
  h->schedule_event = h_schedule_event;
  h->raise_event = h_raise_event;
  h->ledger_add = h_ledger_add;
  h->metric_set = h_metric_set;
  h->series_add = h_series_add;
  h->report = h_report;
  h->log = h_log;
  h->state_write = h_state_write;
  h->state_read = h_state_read;
  h->thread_count = h_thread_count;
  h->neighbour_builds = h_neighbour_builds;
  h->moved_at_most = h_moved_at_most;
}
