/* Step census: each moving grain's own step need (step_census.h). */
#include "step_census.h"

#include "contact.h"

#include <math.h>
#include <slsdem/errors.h>
#include <stdlib.h>

/* The step a contact of speed v_c or a pair closing at v_a across gap g
 * allows, by the adaptive rule (dem_module.c, adaptive_dt). */
typedef struct census_rule {
  const sd_dem_model *m;
  const double *rmin;
  double fc, fr;
} census_rule;

static double contact_need(const census_rule *r, double v_c) {
  return sd_dem_stable_dt_for(r->m, r->rmin, fmax(v_c, 1e-12), r->fc, r->fr);
}

static double closing_need(const census_rule *r, double gap, double v_a) {
  return sd_dem_closing_dt(r->m, r->rmin, gap / v_a, v_a, r->fc, r->fr);
}

enum { BY_FALL, BY_TRAVEL, BY_CONTACT, BY_CLOSING, BY_NONE };

static inline void bind_need(double *need, unsigned char *rule_of, size_t i, double t,
                             unsigned char rule) {
  if (t < need[i]) {
    need[i] = t;
    rule_of[i] = rule;
  }
}

/* Normal elastic energy of a Hertz contact of overlap delta. */
static double hertz_energy(double e_star, double r_star, double delta) {
  return 0.4 * sd_dem_hertz_stiffness(e_star, r_star) * delta * delta * sqrt(delta);
}

int sd_dem_step_census(const sd_dem_model *m, const sd_dem_arrays *a, const double *rmin,
                       double fraction_collision, double fraction_rayleigh, double reach, double dt,
                       sd_dem_census *c) {
  const size_t n = a->n;
  double *need = malloc((n ? n : 1) * sizeof *need);
  unsigned char *rule_of = malloc(n ? n : 1); /* which bound set need[i] */
  if (!need || !rule_of) {
    free(need);
    free(rule_of);
    return SLSDEM_ERR_NOMEM;
  }
  const census_rule rule = {m, rmin, fraction_collision, fraction_rayleigh};
  const int hertz = m->law == SD_DEM_HERTZ;
  double g = sqrt(m->gravity[0] * m->gravity[0] + m->gravity[1] * m->gravity[1] +
                  m->gravity[2] * m->gravity[2]);
  double fall = g > 0.0 ? sqrt(2.0 * reach / g) : INFINITY;
  for (size_t i = 0; i < n; i++) {
    double v = sqrt(a->vx[i] * a->vx[i] + a->vy[i] * a->vy[i] + a->vz[i] * a->vz[i]);
    double travel = v > 0.0 ? reach / v : INFINITY;
    need[i] = fmin(fall, travel);
    rule_of[i] = travel < fall ? BY_TRAVEL : isfinite(fall) ? BY_FALL : BY_NONE;
    for (int ax = 0; ax < 3; ax++) {
      if (!m->wall[ax])
        continue;
      double pos = ax == 0 ? a->x[i] : ax == 1 ? a->y[i] : a->z[i];
      double vel = ax == 0 ? a->vx[i] : ax == 1 ? a->vy[i] : a->vz[i];
      for (int side = 0; side < 2; side++) {
        double gap = (side == 0 ? pos - m->lo[ax] : m->hi[ax] - pos) - a->r[i];
        double towards = side == 0 ? -vel : vel;
        if (gap < 0.0) {
          double v2 = towards * towards;
          if (hertz) {
            double mass = sd_dem_mass(m, a->r[i], a->mat[i]);
            v2 += 2.0 * hertz_energy(m->wall_coef[a->mat[i]].e_star, a->r[i], -gap) / mass;
          }
          bind_need(need, rule_of, i, contact_need(&rule, sqrt(v2)), BY_CONTACT);
        } else if (towards > 0.0) {
          bind_need(need, rule_of, i, closing_need(&rule, gap, towards), BY_CLOSING);
        }
      }
    }
  }
  for (size_t q = 0; q < a->n_pairs; q++) {
    size_t i = (size_t)a->pairs[q].i, j = (size_t)a->pairs[q].j;
    int fi = a->frozen && a->frozen[i], fj = a->frozen && a->frozen[j];
    if (fi && fj)
      continue;
    double d[3];
    double dist = sqrt(sd_dem_field_separation(m, a, i, j, d));
    if (!(dist > 0.0))
      continue;
    double rs = a->r[i] + a->r[j];
    /* closing speed along the line of centres (> 0: the gap shrinks) */
    double closing = -((a->vx[j] - a->vx[i]) * d[0] + (a->vy[j] - a->vy[i]) * d[1] +
                       (a->vz[j] - a->vz[i]) * d[2]) /
                     dist;
    double t;
    unsigned char why = dist < rs ? BY_CONTACT : BY_CLOSING;
    if (dist < rs) {
      double v2 = closing * closing;
      if (hertz) {
        double mi = sd_dem_mass(m, a->r[i], a->mat[i]), mj = sd_dem_mass(m, a->r[j], a->mat[j]);
        double m_star = mi * mj / (mi + mj), r_star = a->r[i] * a->r[j] / rs;
        const sd_dem_coef *k = &m->coef[a->mat[i] * m->n_materials + a->mat[j]];
        v2 += 2.0 * hertz_energy(k->e_star, r_star, rs - dist) / m_star;
      }
      t = contact_need(&rule, sqrt(v2));
    } else if (closing > 0.0) {
      t = closing_need(&rule, dist - rs, closing);
    } else {
      continue;
    }
    bind_need(need, rule_of, i, t, why);
    bind_need(need, rule_of, j, t, why);
  }
  double moving = 0.0, blocks = 0.0, ideal = 0.0, level0 = 0.0, by[5] = {0, 0, 0, 0, 0};
  double moving_full = 0.0, blocks_full = 0.0;
  for (size_t i = 0; i < n; i++) {
    if (a->frozen && a->frozen[i])
      continue;
    moving += 1.0;
    double ratio = need[i] / dt; /* may be below 1: the rule also caps growth */
    int k = 0;
    while (k < SD_DEM_CENSUS_LEVELS && ratio >= 2.0) {
      ratio *= 0.5;
      k++;
    }
    blocks += ldexp(1.0, -k);
    if (!(a->coast && a->coast[i])) {
      moving_full += 1.0;
      blocks_full += ldexp(1.0, -k);
    }
    ideal += fmin(1.0, dt / need[i]);
    level0 += k == 0;
    by[rule_of[i]] += 1.0;
  }
  free(need);
  free(rule_of);
  c->moving += moving;
  c->blocks += blocks;
  c->ideal += ideal;
  c->level0 += level0;
  c->moving_full += moving_full;
  c->blocks_full += blocks_full;
  c->by_contact += by[BY_CONTACT];
  c->by_closing += by[BY_CLOSING];
  c->by_travel += by[BY_TRAVEL];
  c->by_fall += by[BY_FALL];
  c->unbound += by[BY_NONE];
  c->samples += 1.0;
  return 0;
}
