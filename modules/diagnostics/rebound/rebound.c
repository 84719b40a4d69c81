/* diagnostics.rebound: the coefficient of restitution of a grain's collisions,
 * measured from its free flights. In a scene without gravity a grain that
 * touches nothing moves at constant velocity, so every change of velocity
 * between two samples at which it touches nothing is a collision (or several:
 * a sample interval can hold a whole contact). The speed of each flight is
 * recorded; restitution_k = speed_(k+1) / speed_k. For a head-on,
 * frictionless impact on a wall, or on an equal grain in the frame of their
 * centre of mass (the symmetric pair of tests/validation/dynamics_rebound),
 * that is the normal coefficient of restitution of the contact law.
 *
 * The velocity is read between steps, where dynamics.dem stores it half a
 * sub-step before the positions' time; without force that is the velocity
 * itself, and the first sample after a contact already holds the whole
 * impulse of the last contact sub-step (velocity Verlet applies both halves
 * before the positions leave the contact). */
#include "../common/rows.h"
#include <slsdem/slsdem.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_FLIGHTS 64
/* Relative change of velocity between two free samples counted as a
 * collision: force-free velocity Verlet adds exactly zero, so anything above
 * rounding is a contact. */
#define SAME_FLIGHT 1e-12

static const slsdem_param_spec params[] = {
    {"particle", SLSDEM_PARAM_INT, "0", 0, 9.2e18, SLSDEM_PARAM_RANGED, NULL, "1",
     "id of the grain followed"},
};

static const slsdem_field_spec fields[] = {
    {"id", SLSDEM_FIELD_INT64, 1, "1", SLSDEM_READ, 0, 0.0, "follow the grain"},
    {"position", SLSDEM_FIELD_REAL, 3, "m", SLSDEM_READ, 0, 0.0, "contact test"},
    {"radius", SLSDEM_FIELD_REAL, 1, "m", SLSDEM_READ, 0, 0.0, "contact test"},
    {"velocity", SLSDEM_FIELD_REAL, 3, "m/s", SLSDEM_READ, 0, 0.0, "flight speed"},
};

typedef struct rebound_state {
  double speed[MAX_FLIGHTS];
  double last_v[3];
  int32_t flights;    /* flights recorded (at most MAX_FLIGHTS) */
  int32_t in_flight;  /* the last sample was free */
  int32_t overflowed; /* more flights than MAX_FLIGHTS */
  int32_t found;      /* the grain was present at the last sample */
} rebound_state;

typedef struct rebound_self {
  int64_t id;
  rebound_state st;
} rebound_self;

static int create(const slsdem_host *host, void **out) {
  rebound_self *s = calloc(1, sizeof *s);
  if (!s)
    return SLSDEM_ERR_NOMEM;
  *out = s;
  s->id = host->param_int(host->ctx, "particle");
  const slsdem_scene *sc = host->scene(host->ctx);
  if (sc->gravity[0] != 0.0 || sc->gravity[1] != 0.0 || sc->gravity[2] != 0.0) {
    char detail[96];
    snprintf(detail, sizeof detail, "scene.gravity = [%g, %g, %g]", sc->gravity[0], sc->gravity[1],
             sc->gravity[2]);
    host->report(host->ctx, SLSDEM_ERR_INVALID,
                 "diagnostics.rebound needs a scene without gravity: under gravity the speed "
                 "changes in flight and the ratio of flight speeds is not a restitution",
                 detail, "set scene.gravity: [0, 0, 0]");
    return SLSDEM_ERR_INVALID;
  }
  return 0;
}

static void destroy(void *self) { free(self); }

/* 1 when grain i overlaps no other grain and no wall (touching is free: the
 * contact laws act on a positive overlap). */
static int is_free(const slsdem_host *host, slsdem_index i, slsdem_index n) {
  const slsdem_scene *sc = host->scene(host->ctx);
  const slsdem_real *x[3] = {host->field_real(host->ctx, "position", 0),
                             host->field_real(host->ctx, "position", 1),
                             host->field_real(host->ctx, "position", 2)};
  const slsdem_real *r = host->field_real(host->ctx, "radius", 0);
  for (int c = 0; c < 3; c++)
    if (sc->boundary[c] == SLSDEM_BOUNDARY_WALL &&
        (x[c][i] - r[i] < sc->lo[c] || x[c][i] + r[i] > sc->hi[c]))
      return 0;
  for (slsdem_index j = 0; j < n; j++) {
    if (j == i)
      continue;
    double d2 = 0.0;
    for (int c = 0; c < 3; c++) {
      double d = slsdem_min_image(x[c][j] - x[c][i], sc->hi[c] - sc->lo[c],
                                  sc->boundary[c] == SLSDEM_BOUNDARY_PERIODIC);
      d2 += d * d;
    }
    double reach = r[i] + r[j];
    if (d2 < reach * reach)
      return 0;
  }
  return 1;
}

static int sample(rebound_self *s, const slsdem_host *host) {
  rebound_state *st = &s->st;
  slsdem_index n = host->particle_count(host->ctx);
  slsdem_index i = sd_diag_row_of_id(host->field_int64(host->ctx, "id", 0), n, s->id);
  st->found = i >= 0;
  if (i < 0) {
    st->in_flight = 0;
    return 0;
  }
  double v[3];
  for (int c = 0; c < 3; c++)
    v[c] = host->field_real(host->ctx, "velocity", c)[i];
  double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  host->series_add(host->ctx, "speed", speed, "m/s");
  if (!is_free(host, i, n)) {
    st->in_flight = 0;
    return 0;
  }
  int same = st->in_flight;
  if (same) {
    double dv2 = 0.0;
    for (int c = 0; c < 3; c++)
      dv2 += (v[c] - st->last_v[c]) * (v[c] - st->last_v[c]);
    same = sqrt(dv2) <= SAME_FLIGHT * speed;
  }
  if (!same) {
    if (st->flights < MAX_FLIGHTS)
      st->speed[st->flights++] = speed;
    else
      st->overflowed = 1;
  }
  memcpy(st->last_v, v, sizeof v);
  st->in_flight = 1;
  return 0;
}

static int setup(void *self, const slsdem_host *host) { return sample(self, host); }

static int diagnose(void *self, const slsdem_host *host, const slsdem_step *step) {
  (void)step;
  return sample(self, host);
}

static int finish(void *self, const slsdem_host *host) {
  rebound_self *s = self;
  const rebound_state *st = &s->st;
  char key[64];
  host->metric_set(host->ctx, "flights", st->flights, "1");
  for (int k = 0; k < st->flights; k++) {
    snprintf(key, sizeof key, "speed_%d", k + 1);
    host->metric_set(host->ctx, key, st->speed[k], "m/s");
  }
  for (int k = 0; k + 1 < st->flights; k++) {
    if (!(st->speed[k] > 0.0))
      continue; /* a grain at rest that is hit: no ratio */
    double e = st->speed[k + 1] / st->speed[k];
    snprintf(key, sizeof key, "restitution_%d", k + 1);
    host->metric_set(host->ctx, key, e, "1");
    if (k == 0)
      host->metric_set(host->ctx, "restitution", e, "1");
  }
  if (st->flights < 2) {
    char msg[160];
    snprintf(msg, sizeof msg,
             "diagnostics.rebound: grain %lld made %d free flight(s), no collision measured",
             (long long)s->id, (int)st->flights);
    host->log(host->ctx, SLSDEM_LOG_WARN, msg);
  }
  if (st->overflowed)
    host->log(host->ctx, SLSDEM_LOG_WARN,
              "diagnostics.rebound: more than 64 flights; the first 64 are reported");
  return 0;
}

static int save(void *self, const slsdem_host *host) {
  rebound_self *s = self;
  return host->state_write(host->ctx, "state", &s->st, sizeof s->st);
}

static int load(void *self, const slsdem_host *host) {
  rebound_self *s = self;
  return host->state_read(host->ctx, "state", &s->st, sizeof s->st);
}

static const slsdem_module_descriptor descriptor = {
    .header = SLSDEM_ABI_HEADER_INIT(slsdem_module_descriptor),
    .name = "diagnostics.rebound",
    .version = "1.0.0",
    .summary = "coefficient of restitution of a grain's collisions, from its free-flight speeds",
    .rate = SLSDEM_RATE_MACRO,
    .params = params,
    .n_params = SLSDEM_COUNT(params),
    .fields = fields,
    .n_fields = SLSDEM_COUNT(fields),
    .create = create,
    .destroy = destroy,
    .setup = setup,
    .phase = {[SLSDEM_PHASE_DIAGNOSTICS] = diagnose},
    .save = save,
    .load = load,
    .finish = finish,
    .references = "Tsuji, Tanaka, Ishida 1992, Powder Technol. 71:239 (restitution of the "
                  "Hertz-damping law)",
};

SLSDEM_MODULE_DEFINE(descriptor)
