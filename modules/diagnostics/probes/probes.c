/* diagnostics.probes: temperature history, peak temperature and time above the
 * melting point of the grains nearest to named points (thesis IV-2.1, Fig.
 * IV-2.3 to IV-2.5). A probe attaches to the grain whose centre is nearest to
 * its point, once that grain is within `reach` (default one diameter) of it (so a point in a layer
 * that is not deposited yet attaches when the layer arrives), and follows that
 * grain by id from then on. */
#include "../common/rows.h"
#include "../common/track.h"
#include <slsdem/slsdem.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_PROBES 256

static const slsdem_param_spec params[] = {
    {"points", SLSDEM_PARAM_STRING, NULL, 0, 0, 0, NULL, "m",
     "probe points 'x y z; x y z; ...' (at most 256)"},
    {"names", SLSDEM_PARAM_STRING, "", 0, 0, 0, NULL, "-",
     "names of the probes 'a b c' (default p0, p1, ...)"},
    {"threshold", SLSDEM_PARAM_REAL, "0", 0.0, 1e6, SLSDEM_PARAM_RANGED, NULL, "K",
     "melting point of the time above it (0: the grain material's melting_temperature, else "
     "its melting_onset)"},
    {"reach", SLSDEM_PARAM_REAL, "0", 0.0, 1.0, SLSDEM_PARAM_RANGED, NULL, "m",
     "a probe attaches to the nearest grain once its centre is this close to the point (0: "
     "the grain's diameter)"},
    {"every", SLSDEM_PARAM_REAL, "0", 0.0, 1e9, SLSDEM_PARAM_RANGED, NULL, "s",
     "temperature series sampling interval (0: every macro step)"},
};

static const slsdem_param_spec material_props[] = {
    {"melting_temperature", SLSDEM_PARAM_REAL, "0", 0, 0, 0, NULL, "K", "T_m"},
    {"melting_onset", SLSDEM_PARAM_REAL, "0", 0, 0, 0, NULL, "K", "T_ms (used when T_m is 0)"},
};

static const slsdem_field_spec fields[] = {
    {"id", SLSDEM_FIELD_INT64, 1, "1", SLSDEM_READ, 0, 0.0, "follow the grain"},
    {"position", SLSDEM_FIELD_REAL, 3, "m", SLSDEM_READ, 0, 0.0, "nearest grain"},
    {"radius", SLSDEM_FIELD_REAL, 1, "m", SLSDEM_READ, 0, 0.0, "attach reach"},
    {"material", SLSDEM_FIELD_INT32, 1, "1", SLSDEM_READ, 0, 0.0, "melting point"},
    {"temperature", SLSDEM_FIELD_REAL, 1, "K", SLSDEM_READ, 0, 0.0, "the probed value"},
};

typedef struct probe {
  char name[48];
  double p[3];
  int64_t id; /* -1 until attached */
  double peak, above, t_attach, threshold, last_t;
} probe;

typedef struct probes_self {
  probe *pr;
  int n;
  double threshold, reach, every, next;
  int32_t n_materials;
  double *tm;
} probes_self;

static int create(const slsdem_host *host, void **out) {
  probes_self *s = calloc(1, sizeof *s);
  if (!s)
    return SLSDEM_ERR_NOMEM;
  *out = s;
  double *xyz = malloc(3 * MAX_PROBES * sizeof *xyz);
  if (!xyz)
    return SLSDEM_ERR_NOMEM;
  const char *pts = host->param_string(host->ctx, "points");
  int n = sd_parse_points3(pts, xyz, MAX_PROBES);
  if (n <= 0) {
    free(xyz);
    host->report(host->ctx, SLSDEM_ERR_INVALID, "points is not a list 'x y z; x y z; ...'", pts,
                 "write points: '1e-3 5e-4 3e-4; 1e-3 5e-4 2e-4' (at most 256)");
    return SLSDEM_ERR_INVALID;
  }
  s->pr = calloc((size_t)n, sizeof *s->pr);
  if (!s->pr) {
    free(xyz);
    return SLSDEM_ERR_NOMEM;
  }
  s->n = n;
  const char *names = host->param_string(host->ctx, "names");
  const char *q = names ? names : "";
  for (int k = 0; k < n; k++) {
    memcpy(s->pr[k].p, xyz + 3 * k, 3 * sizeof(double));
    s->pr[k].id = -1;
    s->pr[k].peak = -INFINITY;
    while (*q == ' ' || *q == ',' || *q == ';')
      q++;
    size_t len = strcspn(q, " ,;");
    if (len > 0) {
      if (len >= sizeof s->pr[k].name)
        len = sizeof s->pr[k].name - 1;
      memcpy(s->pr[k].name, q, len);
      s->pr[k].name[len] = 0;
      q += len;
    } else {
      snprintf(s->pr[k].name, sizeof s->pr[k].name, "p%d", k);
    }
  }
  free(xyz);
  s->threshold = host->param_real(host->ctx, "threshold");
  s->reach = host->param_real(host->ctx, "reach");
  s->every = host->param_real(host->ctx, "every");
  s->n_materials = host->material_count(host->ctx);
  s->tm = calloc(s->n_materials > 0 ? (size_t)s->n_materials : 1, sizeof *s->tm);
  if (!s->tm)
    return SLSDEM_ERR_NOMEM;
  for (int32_t m = 0; m < s->n_materials; m++) {
    double tm = host->material_real(host->ctx, m, "melting_temperature");
    if (!(tm > 0.0))
      tm = host->material_real(host->ctx, m, "melting_onset");
    s->tm[m] = s->threshold > 0.0 ? s->threshold : tm;
  }
  return 0;
}

static void destroy(void *self) {
  probes_self *s = self;
  if (!s)
    return;
  free(s->pr);
  free(s->tm);
  free(s);
}

static void attach(probes_self *s, const slsdem_host *host, double t) {
  slsdem_index n = host->particle_count(host->ctx);
  const slsdem_real *x = host->field_real(host->ctx, "position", 0);
  const slsdem_real *y = host->field_real(host->ctx, "position", 1);
  const slsdem_real *z = host->field_real(host->ctx, "position", 2);
  const slsdem_real *r = host->field_real(host->ctx, "radius", 0);
  const int64_t *id = host->field_int64(host->ctx, "id", 0);
  const int32_t *mat = host->field_int32(host->ctx, "material", 0);
  const slsdem_scene *sc = host->scene(host->ctx);
  for (int k = 0; k < s->n; k++) {
    probe *p = s->pr + k;
    if (p->id >= 0)
      continue;
    double best = INFINITY;
    slsdem_index bi = -1;
    for (slsdem_index i = 0; i < n; i++) {
      double d[3] = {x[i] - p->p[0], y[i] - p->p[1], z[i] - p->p[2]};
      double d2 = 0.0;
      for (int c = 0; c < 3; c++) {
        double dc = slsdem_min_image(d[c], sc->hi[c] - sc->lo[c],
                                     sc->boundary[c] == SLSDEM_BOUNDARY_PERIODIC);
        d2 += dc * dc;
      }
      if (d2 < best) {
        best = d2;
        bi = i;
      }
    }
    if (bi < 0)
      continue;
    double reach = s->reach > 0.0 ? s->reach : 2.0 * r[bi];
    if (sqrt(best) <= reach * (1.0 + 1e-9)) {
      p->id = id[bi];
      p->t_attach = t;
      p->last_t = t;
      int32_t m = mat[bi] >= 0 && mat[bi] < s->n_materials ? mat[bi] : 0;
      p->threshold = s->tm[m];
    }
  }
}

/* Samples at time t: the time above the melting point is accumulated over the
 * step ending at t with the end-of-step temperature (first order in dt; the
 * series resolves the history). */
static int sample(probes_self *s, const slsdem_host *host, double t, int record) {
  attach(s, host, t);
  slsdem_index n = host->particle_count(host->ctx);
  const int64_t *id = host->field_int64(host->ctx, "id", 0);
  const slsdem_real *temp = host->field_real(host->ctx, "temperature", 0);
  char key[96];
  for (int k = 0; k < s->n; k++) {
    probe *p = s->pr + k;
    if (p->id < 0)
      continue;
    slsdem_index i = sd_diag_row_of_id(id, n, p->id);
    if (i < 0)
      continue; /* the grain was removed: the probe keeps what it had */
    double T = temp[i];
    if (T > p->peak)
      p->peak = T;
    if (p->threshold > 0.0 && T >= p->threshold)
      p->above += t - p->last_t;
    p->last_t = t;
    if (record) {
      snprintf(key, sizeof key, "%s.temperature", p->name);
      host->series_add(host->ctx, key, T, "K");
    }
  }
  return 0;
}

static int setup(void *self, const slsdem_host *host) {
  probes_self *s = self;
  double t = host->time(host->ctx);
  s->next = t + s->every;
  return sample(s, host, t, 1);
}

static int diagnose(void *self, const slsdem_host *host, const slsdem_step *step) {
  probes_self *s = self;
  double t = step->t + step->dt;
  int record = 1;
  if (s->every > 0.0) {
    record = t >= s->next;
    while (s->next <= t)
      s->next += s->every;
  }
  return sample(s, host, t, record);
}

static int finish(void *self, const slsdem_host *host) {
  probes_self *s = self;
  char key[96];
  int attached = 0;
  for (int k = 0; k < s->n; k++) {
    probe *p = s->pr + k;
    if (p->id < 0) {
      char msg[160];
      snprintf(msg, sizeof msg, "diagnostics.probes: probe %s never found a grain", p->name);
      host->log(host->ctx, SLSDEM_LOG_WARN, msg);
      continue;
    }
    attached++;
    snprintf(key, sizeof key, "%s.peak_temperature", p->name);
    host->metric_set(host->ctx, key, p->peak, "K");
    snprintf(key, sizeof key, "%s.time_above_melt", p->name);
    host->metric_set(host->ctx, key, p->above, "s");
    snprintf(key, sizeof key, "%s.grain_id", p->name);
    host->metric_set(host->ctx, key, (double)p->id, "1");
  }
  host->metric_set(host->ctx, "attached", attached, "1");
  return 0;
}

static int save(void *self, const slsdem_host *host) {
  probes_self *s = self;
  int rc = host->state_write(host->ctx, "probes", s->pr, (size_t)s->n * sizeof *s->pr);
  if (rc == 0)
    rc = host->state_write(host->ctx, "next", &s->next, sizeof s->next);
  return rc;
}

static int load(void *self, const slsdem_host *host) {
  probes_self *s = self;
  int rc = host->state_read(host->ctx, "probes", s->pr, (size_t)s->n * sizeof *s->pr);
  if (rc == 0)
    rc = host->state_read(host->ctx, "next", &s->next, sizeof s->next);
  return rc;
}

static const slsdem_module_descriptor descriptor = {
    .header = SLSDEM_ABI_HEADER_INIT(slsdem_module_descriptor),
    .name = "diagnostics.probes",
    .version = "1.0.0",
    .summary = "temperature history, peak temperature and time above melting at probe points",
    .rate = SLSDEM_RATE_MACRO,
    .params = params,
    .n_params = SLSDEM_COUNT(params),
    .material_props = material_props,
    .n_material_props = SLSDEM_COUNT(material_props),
    .fields = fields,
    .n_fields = SLSDEM_COUNT(fields),
    .create = create,
    .destroy = destroy,
    .setup = setup,
    .phase = {[SLSDEM_PHASE_DIAGNOSTICS] = diagnose},
    .save = save,
    .load = load,
    .finish = finish,
    .references = "Liu 2017, PhD thesis (ENSAM), IV-2.1 (temperature of grains at positions)",
};

SLSDEM_MODULE_DEFINE(descriptor)
