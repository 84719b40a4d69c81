/* Granular-dynamics kernel: forces, walls, velocity Verlet, freezing. */
#include "dem_system.h"
#include "contact.h"

#include <float.h>
#include <math.h>
#include <slsdem/errors.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#endif

/* no fused multiply-adds: the vectorised and scalar contact loops must give
 * the same bits on every instruction set */
#ifdef __clang__
#pragma STDC FP_CONTRACT OFF
#endif

#define SD_PI 3.14159265358979323846

int sd_dem_model_prepare(sd_dem_model *m) {
  int32_t n = m->n_materials;
  free(m->coef);
  free(m->wall_coef);
  m->coef = calloc((size_t)(n * n > 0 ? n * n : 1), sizeof *m->coef);
  m->wall_coef = calloc((size_t)(n > 0 ? n : 1), sizeof *m->wall_coef);
  if (!m->coef || !m->wall_coef)
    return SLSDEM_ERR_NOMEM;
  m->rotation = m->tangential || m->rolling;
  double cache_e[16], cache_alpha[16];
  int n_cache = 0;
  for (int32_t a = 0; a < n; a++)
    for (int32_t b = 0; b <= n; b++) {
      const sd_dem_material *ma = &m->mat[a];
      sd_dem_coef *c = b < n ? &m->coef[a * n + b] : &m->wall_coef[a];
      double e;
      if (b < n) {
        const sd_dem_material *mb = &m->mat[b];
        c->e_star = sd_dem_effective_modulus(ma->youngs, ma->poisson, mb->youngs, mb->poisson);
        c->g_star =
            sd_dem_effective_shear_modulus(ma->youngs, ma->poisson, mb->youngs, mb->poisson);
        e = sqrt(ma->restitution * mb->restitution);
        c->mu = sqrt(ma->friction * mb->friction);
        c->mu_roll = sqrt(ma->rolling_friction * mb->rolling_friction);
      } else { /* a rigid wall: the particle's compliance only */
        c->e_star = ma->youngs / (1.0 - ma->poisson * ma->poisson);
        c->g_star = ma->youngs / (2.0 * (1.0 + ma->poisson)) / (2.0 - ma->poisson);
        e = ma->restitution;
        c->mu = ma->friction;
        c->mu_roll = ma->rolling_friction;
      }
      /* alpha only depends on e: reuse one computed before */
      c->alpha = -1.0;
      for (int k = 0; k < n_cache; k++)
        if (cache_e[k] == e)
          c->alpha = cache_alpha[k];
      if (c->alpha < 0.0) {
        c->alpha = m->law == SD_DEM_HERTZ ? sd_dem_tsuji_alpha(e, m->clamp) : 0.0;
        if (n_cache < 16) {
          cache_e[n_cache] = e;
          cache_alpha[n_cache++] = c->alpha;
        }
      }
      if (m->law == SD_DEM_HERTZ && c->alpha < 0.0)
        return SLSDEM_ERR_INVALID;
    }
  return 0;
}

void sd_dem_model_free(sd_dem_model *m) {
  free(m->coef);
  free(m->wall_coef);
  m->coef = m->wall_coef = NULL;
}

void sd_dem_scratch_free(sd_dem_scratch *s) {
  free(s->pf);
  free(s->pe);
  free(s->vp);
  free(s->fk);
  free(s->chunks);
  free(s->row_work);
  free(s->pair_work);
  free(s->bounds);
  sd_dem_owned *o = &s->owned;
  free(o->bounds);
  free(o->start);
  free(o->entries);
  free(o->defer_start);
  free(o->defer_n);
  free(o->defer_q);
  free(o->defer_h);
  free(o->block_pair_cost);
  free(o->block_step_cost);
  free(o->pair_seconds);
  free(o->share_cost);
  free(o->finish_seconds);
  free(o->ghost_rows);
  free(o->entry_slot);
  free(o->entry_pairs);
  free(o->ghost);
  free(o->entry_skip);
  free(o->block_count);
  free(s->acc_prev);
  free(s->acc_now);
  free(s->rate_prev);
  free(s->rate_now);
  free(s->rate_mark);
  free(s->fast_pairs);
  free(s->fine_rows);
  free(s->skip_bits);
  memset(s, 0, sizeof *s);
}

/* Scratch rows start on a 128-byte boundary: a packed row (16 doubles) then
 * fills exactly two cache lines and a force row (8) one. malloc's large
 * blocks start 16 bytes past a page, which made every row straddle one line
 * more. The content is kept across a growth. */
static int grow(double **p, size_t *cap, size_t need, size_t per) {
  if (need <= *cap && *p)
    return 0;
  size_t c = *cap ? *cap : 256;
  while (c < need)
    c *= 2;
  void *q = NULL;
  if (posix_memalign(&q, 128, c * per * sizeof(double)) != 0)
    return SLSDEM_ERR_NOMEM;
  if (*p)
    memcpy(q, *p, *cap * per * sizeof(double));
  free(*p);
  *p = q;
  *cap = c;
  return 0;
}

/* Constants of one contact that depend only on the pair (R*, m*, materials),
 * not on its state: taken out of the per-step work. */
typedef struct contact_consts {
  double kn; /* Hertz: 4/3 E* sqrt(R*) (F = kn delta^(3/2)); linear: k */
  double cn; /* Hertz: alpha sqrt(m* kn) (times delta^(1/4)); linear: c */
  double kt; /* Hertz: 8 G* sqrt(R*) (times sqrt(delta)); linear: kt */
  double ct; /* Hertz: alpha sqrt(m* 8 G* sqrt(R*)) (times delta^(1/4)); linear: ct */
  double mu; /* Coulomb friction */
  double m_star, r_star;
} contact_consts;

static inline void contact_consts_set(const sd_dem_model *m, const sd_dem_coef *c, double r_star,
                                      double m_star, contact_consts *k) {
  k->mu = c->mu;
  k->m_star = m_star;
  k->r_star = r_star;
  if (m->law == SD_DEM_HERTZ) {
    double sr = sqrt(r_star);
    k->kn = 4.0 / 3.0 * c->e_star * sr;
    k->cn = c->alpha * sqrt(m_star * k->kn);
    k->kt = 8.0 * c->g_star * sr; /* Mindlin: 8 G* a, a = sqrt(R* delta) */
    k->ct = c->alpha * sqrt(m_star * k->kt);
  } else {
    k->kn = m->linear_k;
    k->cn = m->linear_c;
    k->kt = m->linear_kt_ratio * m->linear_k;
    k->ct = m->linear_c * sqrt(m->linear_kt_ratio);
  }
}

/* Normal and tangential force of one contact, in the frame of i. Inputs:
 * n (unit, from i to j), overlap, relative velocity of i's contact point with
 * respect to j's (vr), the pair's constants; history (may be NULL) is
 * advanced by the slip (relative displacement of the contact points over the
 * last step). Output: force on i (f), the normal magnitude, and the elastic
 * energy of the normal spring (e_normal). Returns the elastic energy stored
 * (normal and tangential). */
static inline double contact_force(const sd_dem_model *m, const contact_consts *k, double delta,
                                   const double n[3], const double vr[3], double *hist,
                                   const double slip[3], double f[3], double *fn_out,
                                   double *e_normal) {
  double vn = vr[0] * n[0] + vr[1] * n[1] + vr[2] * n[2]; /* = d(delta)/dt */
  double fn, kt, etat, energy;
  if (m->law == SD_DEM_HERTZ) {
    double sd = sqrt(delta), qd = sqrt(sd);
    fn = k->kn * delta * sd + k->cn * qd * vn; /* alpha sqrt(m k) delta^(1/4) */
    energy = 0.4 * k->kn * delta * delta * sd;
    kt = k->kt * sd;
    etat = k->ct * qd;
  } else {
    fn = k->kn * delta + k->cn * vn;
    energy = 0.5 * k->kn * delta * delta;
    kt = k->kt;
    etat = k->ct;
  }
  *e_normal = energy;
  if (m->clamp && fn < 0.0)
    fn = 0.0;
  /* repulsion pushes i away from j: along -n */
  f[0] = -fn * n[0];
  f[1] = -fn * n[1];
  f[2] = -fn * n[2];
  *fn_out = fn;
  if (hist) {
    double vt[3] = {vr[0] - vn * n[0], vr[1] - vn * n[1], vr[2] - vn * n[2]};
    /* rotate the stored spring into the current tangent plane, keeping its
     * length, then add this step's slip */
    double h[3] = {hist[0], hist[1], hist[2]};
    double hn = h[0] * n[0] + h[1] * n[1] + h[2] * n[2];
    double h2 = h[0] * h[0] + h[1] * h[1] + h[2] * h[2];
    h[0] -= hn * n[0];
    h[1] -= hn * n[1];
    h[2] -= hn * n[2];
    double p2 = h[0] * h[0] + h[1] * h[1] + h[2] * h[2];
    /* the length correction is 1 + hn^2 / (2 p2): skip it below rounding */
    if (p2 > 0.0 && hn * hn > 1e-15 * p2) {
      double s = sqrt(h2 / p2);
      h[0] *= s;
      h[1] *= s;
      h[2] *= s;
    }
    /* the slip of the last drift (v at the half step times its dt), in the
     * tangent plane: the spring follows the real displacement */
    double sn = slip[0] * n[0] + slip[1] * n[1] + slip[2] * n[2];
    for (int q = 0; q < 3; q++)
      h[q] += slip[q] - sn * n[q];
    double ft[3];
    for (int q = 0; q < 3; q++)
      ft[q] = -kt * h[q] - etat * vt[q];
    double ft2 = ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2];
    double cap = k->mu * fn;
    if (ft2 > cap * cap) {
      /* sliding: Coulomb, and the spring is shortened to match (LAMMPS'
       * history rescaling) */
      double ratio = ft2 > 0.0 ? cap / sqrt(ft2) : 0.0;
      for (int q = 0; q < 3; q++) {
        ft[q] *= ratio;
        h[q] = kt > 0.0 ? -(ft[q] + etat * vt[q]) / kt : 0.0;
      }
    }
    energy += 0.5 * kt * (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    for (int q = 0; q < 3; q++) {
      hist[q] = h[q];
      f[q] += ft[q];
    }
  }
  return energy;
}

static inline void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Rolling resistance (constant-torque model, regularised near zero spin):
 * M = -mu_r R* F_n w_rel / max(|w_rel|, w_c). */
static inline void rolling_torque(double mu_r, double r_star, double fn, const double wrel[3],
                                  double wc, double t[3]) {
  double w = sqrt(wrel[0] * wrel[0] + wrel[1] * wrel[1] + wrel[2] * wrel[2]);
  double s = -mu_r * r_star * fn / (w > wc ? w : wc);
  t[0] = s * wrel[0];
  t[1] = s * wrel[1];
  t[2] = s * wrel[2];
}

/* Per-particle scratch rows of the step (PK doubles each, two cache lines): a
 * packed copy of what the pair loop reads for every listed pair, so that a
 * pair touches two lines per particle instead of one line in each of ten
 * arrays. The half-step velocity and spin, which only contacts with history
 * read, fill the free slots (for the eight- and four-pair loops; the scalar
 * one reads the fields). Mass, material and the frozen flag, which only
 * the scalar code reads, come from the fields: with the spin in the row the
 * lanes need no gathers of it (six per group). */
enum {
  PK = SD_DEM_ROW_DOUBLES,
  PK_X = 0,                 /* x, y, z, r, half-step spin (3), half-step vx */
  PK_W = 4,                 /* the half-step spin's first slot */
  PK_VP = 8,                /* predicted full-step velocity (3) and spin (3), half-step vy, vz */
  FK = SD_DEM_FORCE_DOUBLES /* per-particle force (3) and torque (3) accumulators */
};

/* Half-step velocity (3) and spin (3) of row i: the last drift (history slip). */
static inline void half_step_motion(const sd_dem_arrays *a, size_t i, int rot, double u[6]) {
  u[0] = a->vx[i];
  u[1] = a->vy[i];
  u[2] = a->vz[i];
  u[3] = rot ? a->wx[i] : 0.0;
  u[4] = rot ? a->wy[i] : 0.0;
  u[5] = rot ? a->wz[i] : 0.0;
}

/* The constants of the last pair seen (monodisperse beds reuse them). */
typedef struct pair_memo {
  double ri, rj;
  int32_t mi, mj;
  contact_consts k;
} pair_memo;

static inline void memo_init(pair_memo *memo) {
  memset(memo, 0, sizeof *memo);
  memo->ri = memo->rj = -1.0; /* matches no radius */
}

/* Minimum-image vector from packed row pi to pj; returns its squared length. */
static inline double row_separation(const sd_dem_model *m, const double *pi, const double *pj,
                                    double d[3]) {
  for (int c = 0; c < 3; c++)
    d[c] = slsdem_min_image(pj[c] - pi[c], m->length[c], m->periodic[c]);
  return d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
}

/* The constants of a pair of radii ri, rj and materials mi, mj, recomputed
 * only when they differ from the last pair's. */
static inline const contact_consts *memo_consts(const sd_dem_model *m, pair_memo *memo, double ri,
                                                double rj, int32_t mi, int32_t mj) {
  if (!(ri == memo->ri && rj == memo->rj && mi == memo->mi && mj == memo->mj)) {
    double mass_i = sd_dem_mass(m, ri, mi), mass_j = sd_dem_mass(m, rj, mj);
    contact_consts_set(m, &m->coef[mi * m->n_materials + mj], ri * rj / (ri + rj),
                       mass_i * mass_j / (mass_i + mass_j), &memo->k);
    memo->ri = ri;
    memo->rj = rj;
    memo->mi = mi;
    memo->mj = mj;
  }
  return &memo->k;
}

typedef sd_dem_stats step_stats;

static inline void stats_init(step_stats *st) {
  st->max_ov = 0.0;
  st->v_eq2 = 0.0;
  st->approach_v = 0.0;
  st->approach_t = INFINITY;
  for (int k = 0; k < SD_DEM_CLOSING_BINS; k++)
    st->closing_t[k] = INFINITY;
  st->contacts = 0;
  st->horizon = INFINITY;
}

/* The stats' horizon for the pairs of a step of length dt measured at its
 * start, and for walls noted at its end for the next step (which is at most
 * growth_cap dt long): sd_dem_model.growth_cap. */
static inline double pair_horizon(const sd_dem_model *m, double dt) {
  return m->growth_cap > 0.0 ? (1.0 + 2.0 * m->growth_cap) * dt : INFINITY;
}

static inline double next_horizon(const sd_dem_model *m, double dt) {
  return m->growth_cap > 0.0 ? pair_horizon(m, m->growth_cap * dt) : INFINITY;
}

/* Velocity of i's contact point relative to j's: rows vi, vj hold velocity
 * (3) and spin (3); li, lj are the levers, n the unit normal from i to j. */
static inline void contact_point_velocity(const double *vi, const double *vj, double li, double lj,
                                          const double n[3], int rot, double vr[3]) {
  for (int c = 0; c < 3; c++)
    vr[c] = vi[c] - vj[c];
  if (rot) {
    double w[3] = {li * vi[3] + lj * vj[3], li * vi[4] + lj * vj[4], li * vi[5] + lj * vj[5]};
    double wn[3];
    cross(w, n, wn);
    for (int c = 0; c < 3; c++)
      vr[c] += wn[c];
  }
}

/* The binary exponent of a positive finite x (floor(log2 x)), from its bits. */
static inline int exponent_of(double x) {
  uint64_t b;
  memcpy(&b, &x, sizeof b);
  return (int)((b >> 52) & 0x7ff) - 1023;
}

/* The closing bin of a speed v with v^2 = num / den (num, den > 0): v^2 lies
 * in [2^(E-1), 2^(E+1)) for E the difference of their exponents, so the bin
 * of 2^(E+1) holds v or one above it. */
static inline int closing_bin_of_ratio(double num, double den) {
  int e = exponent_of(num) - exponent_of(den) + 1 + 32; /* bin k: v^2 < 2^(2k - 30) */
  int k = e >> 1;
  return k < 0 ? 0 : k > SD_DEM_CLOSING_BINS - 1 ? SD_DEM_CLOSING_BINS - 1 : k;
}

/* A listed pair not in contact: its closing speed along the line of centres
 * and the time its gap would take to close, for the step proposal. */
static inline void note_approach(step_stats *st, double dx, double dy, double dz, double d2,
                                 double rs, const double *vi, const double *vj) {
  double dot = dx * (vi[0] - vj[0]) + dy * (vi[1] - vj[1]) + dz * (vi[2] - vj[2]);
  /* The closing speed is dot / d and the time to contact (d - rs) d / dot.
   * Most pairs change neither the largest speed nor their bin's shortest
   * time, so the square root and the divisions are taken only for a pair
   * that passes a test without them, with a margin far above rounding: the
   * result is that of computing every pair. (d - rs) >= (d2 - rs^2) / (2 d),
   * so the time is at least (d2 - rs^2) / (2 dot). Its bin is found from the
   * exponents of dot^2 and d2, one above the speed's own at most (so its top
   * speed is at least the pair's). */
  const double margin = 1.0 + 1e-9;
  double av = st->approach_v;
  int speed = dot * dot * margin > av * av * d2;
  /* one branch, rarely taken: whether a pair closes is a coin toss that a
   * branch of its own mispredicts; and most closing pairs are beyond the
   * horizon, which is tested before the bin (its load waits on the bin) */
  int near = !(d2 - rs * rs >= 2.0 * dot * st->horizon * margin);
  if (!((dot > 0.0) & (speed | near)))
    return;
  int k = closing_bin_of_ratio(dot * dot, d2);
  double at = st->closing_t[k];
  int time = near & !(d2 - rs * rs >= 2.0 * dot * at * margin);
  if (!(speed | time))
    return;
  double d = sqrt(d2);
  double w = dot / d;
  if (w > av)
    st->approach_v = w;
  if (!time) /* the times are not shorter (approach_t <= at) */
    return;
  double tgap = (d - rs) / w;
  if (tgap < st->approach_t)
    st->approach_t = tgap;
  if (tgap < at)
    st->closing_t[k] = tgap;
}

/* One listed pair: 1 and the force on i, the torques on i and j in out[9]
 * and the stored energy in *e when in contact; 0 when not (out untouched). */
static inline int pair_kernel(const sd_dem_model *m, const sd_dem_arrays *a, const double *P,
                              size_t i, size_t j, double *hx, double *hy, double *hz, size_t q,
                              double dt_hist, int rot, int approach, pair_memo *memo,
                              step_stats *st, double out[9], double *e) {
  const double *pi = P + PK * i, *pj = P + PK * j;
  double sep[3], d2 = row_separation(m, pi, pj, sep);
  double dx = sep[0], dy = sep[1], dz = sep[2];
  double ri = pi[3], rj = pj[3], rs = ri + rj;
  if (a->frozen && a->frozen[i] && a->frozen[j])
    return 0; /* both frozen */
  if (d2 >= rs * rs || d2 == 0.0) {
    if (hx && d2 >= rs * rs)
      hx[q] = hy[q] = hz[q] = 0.0; /* contact lost: spring released */
    if (approach && d2 > 0.0)
      note_approach(st, dx, dy, dz, d2, rs, pi + PK_VP, pj + PK_VP);
    return 0;
  }
  int32_t mi = a->mat[i], mj = a->mat[j];
  const contact_consts *k = memo_consts(m, memo, ri, rj, mi, mj);
  double d = sqrt(d2), inv = 1.0 / d;
  double nv[3] = {dx * inv, dy * inv, dz * inv};
  double delta = rs - d;
  double rmin = ri < rj ? ri : rj;
  if (delta > st->max_ov * rmin)
    st->max_ov = delta / rmin;
  const double *vi = pi + PK_VP, *vj = pj + PK_VP;
  /* levers from the centres to the contact point */
  double li = ri - 0.5 * delta, lj = rj - 0.5 * delta;
  double vr[3];
  contact_point_velocity(vi, vj, li, lj, nv, rot, vr);
  double hist[3], *hp = NULL;
  if (hx) {
    hist[0] = hx[q];
    hist[1] = hy[q];
    hist[2] = hz[q];
    hp = hist;
  }
  double f[3], fn, en;
  double slip[3] = {0.0, 0.0, 0.0};
  if (hp && dt_hist > 0.0) {
    /* v_{n-1/2}: the velocities the last drift used */
    double us[3];
    double ui[6], uj[6];
    half_step_motion(a, i, rot, ui);
    half_step_motion(a, j, rot, uj);
    contact_point_velocity(ui, uj, li, lj, nv, rot, us);
    for (int c = 0; c < 3; c++)
      slip[c] = us[c] * dt_hist;
  }
  *e = contact_force(m, k, delta, nv, vr, hp, slip, f, &fn, &en);
  if (hp) {
    hx[q] = hist[0];
    hy[q] = hist[1];
    hz[q] = hist[2];
  }
  st->contacts++;
  {
    /* the speed of an impact that carries this contact's energy: its
     * collision time bounds the next step */
    double vn = vr[0] * nv[0] + vr[1] * nv[1] + vr[2] * nv[2];
    double v2 = vn * vn + 2.0 * en / k->m_star;
    if (v2 > st->v_eq2)
      st->v_eq2 = v2;
  }
  out[0] = f[0];
  out[1] = f[1];
  out[2] = f[2];
  if (rot) {
    /* the tangential part of f acts at the contact point */
    double fnn = f[0] * nv[0] + f[1] * nv[1] + f[2] * nv[2];
    double ft[3] = {f[0] - fnn * nv[0], f[1] - fnn * nv[1], f[2] - fnn * nv[2]};
    double tq[3];
    cross(nv, ft, tq);
    double ti[3] = {li * tq[0], li * tq[1], li * tq[2]};
    double tj[3] = {lj * tq[0], lj * tq[1], lj * tq[2]};
    const sd_dem_coef *c = &m->coef[mi * m->n_materials + mj];
    if (m->rolling && c->mu_roll > 0.0) {
      double r_star = k->r_star, m_star = k->m_star;
      double wrel[3] = {vi[3] - vj[3], vi[4] - vj[4], vi[5] - vj[5]};
      double tr[3];
      rolling_torque(c->mu_roll, r_star, fn, wrel, 1e-3 * sqrt(fn / (m_star * r_star) + 1e-300),
                     tr);
      for (int c3 = 0; c3 < 3; c3++) {
        ti[c3] += tr[c3];
        tj[c3] -= tr[c3];
      }
    }
    for (int c3 = 0; c3 < 3; c3++) {
      out[3 + c3] = ti[c3];
      out[6 + c3] = tj[c3];
    }
  }
  return 1;
}

/* A wall not touched (overlap delta <= 0) that the grain closes on at speed
 * towards: for the step proposal. */
static inline void note_wall_approach(step_stats *st, double delta, double towards) {
  /* one branch, rarely taken (as in note_approach): whether a grain of a
   * ringing bed moves towards the floor is a coin toss */
  int faster = towards > st->approach_v;
  int near = !(-delta > st->horizon * towards * (1.0 + 1e-9));
  if (!((towards > 0.0) & (faster | near)))
    return;
  if (faster)
    st->approach_v = towards;
  int k = closing_bin_of_ratio(towards * towards, 1.0);
  /* divide only when the quotient can be a new minimum (the margin keeps
   * every candidate the rounding of the product could hide) */
  double at = st->closing_t[k] > st->approach_t ? st->closing_t[k] : st->approach_t;
  if (near & !(-delta > at * towards * (1.0 + 1e-9))) {
    double tgap = -delta / towards;
    if (tgap < st->approach_t)
      st->approach_t = tgap;
    if (tgap < st->closing_t[k])
      st->closing_t[k] = tgap;
  }
}

/* What a step notes of a grain's contact with a wall: its overlap delta
 * (radius ri) and the speed towards the wall with the energy en stored
 * (mass mi) for the step proposal (row_prepare, and lanes_finish for the
 * walls the lanes took). */
static inline void note_wall_contact(step_stats *st, double delta, double ri, double towards,
                                     double en, double mi) {
  if (delta > st->max_ov * ri)
    st->max_ov = delta / ri;
  st->contacts++;
  double v2 = towards * towards + 2.0 * en / mi;
  if (v2 > st->v_eq2)
    st->v_eq2 = v2;
}

/* Whether one thread's pair loop skips the pair of rows i and j: one of
 * them coasting (apart and not closing), or both frozen (pair_skip_bits
 * and the loops that read the marks pair by pair). */
static inline unsigned pair_skipped(const uint8_t *coast, const int32_t *frozen, size_t i,
                                    size_t j) {
  unsigned sk = coast ? (coast[i] | coast[j]) != 0 : 0u;
  if (frozen)
    sk |= (unsigned)((frozen[i] != 0) & (frozen[j] != 0));
  return sk;
}

/* Distance from the centre at pos to the wall on side 0 (lo) or 1 (hi) of
 * axis ax; the closing speed on it is -v[ax] (side 0) or v[ax] (side 1). */
static inline double wall_gap(const sd_dem_model *m, const double pos[3], int ax, int side) {
  return side == 0 ? pos[ax] - m->lo[ax] : m->hi[ax] - pos[ax];
}

/* A row's mass, inverse mass and inverse moment of inertia, computed anew
 * only when its radius or material differ from the last row's: the two
 * dependent divisions per row and pass held a fifth of the finishing pass's
 * samples in a landing bed. The same expressions, so the same bits. */
typedef struct row_inertia {
  double r;
  int32_t mat;
  double m, im, ii;
} row_inertia;

static inline void row_inertia_init(row_inertia *c) {
  c->r = -1.0; /* matches no radius */
  c->mat = -1;
  c->m = c->im = c->ii = 0.0;
}

static inline const row_inertia *inertia_of(const sd_dem_model *m, row_inertia *c, double r,
                                            int32_t mat) {
  if (!(r == c->r && mat == c->mat)) {
    c->r = r;
    c->mat = mat;
    c->m = sd_dem_mass(m, r, mat);
    c->im = 1.0 / c->m;
    c->ii = c->im / (0.4 * r * r);
  }
  return c;
}

/* What particle_prepare notes of a coasting row (its walls' approach, from
 * the same predicted velocity), without the packed row it does not need.
 * Returns 1 if the row touches a wall: the classification's premise failed. */
static inline int coast_prepare(const sd_dem_model *m, const sd_dem_arrays *a, size_t i,
                                double half_prev, double ri, double im, step_stats *st) {
  double pos[3] = {a->x[i], a->y[i], a->z[i]};
  double v[3] = {a->vx[i] + half_prev * a->fx[i] * im, a->vy[i] + half_prev * a->fy[i] * im,
                 a->vz[i] + half_prev * a->fz[i] * im};
  int touch = 0;
  for (int ax = 0; ax < 3; ax++) {
    if (!m->wall[ax])
      continue;
    for (int side = 0; side < 2; side++) {
      double delta = ri - wall_gap(m, pos, ax, side);
      if (delta > 0.0)
        touch = 1;
      else
        note_wall_approach(st, delta, side == 0 ? -v[ax] : v[ax]);
    }
  }
  return touch;
}

/* Gravity, walls and blade of particle i into F (force, torque); fills its
 * packed row. Returns the elastic energy stored in its wall contacts. */
static inline double row_prepare(const sd_dem_model *m, const sd_dem_arrays *a, size_t i, double *P,
                                 double *F, step_stats *st, double mi);

static inline double particle_prepare(const sd_dem_model *m, const sd_dem_arrays *a, size_t i,
                                      double half_prev, int rot, double *P, double *F,
                                      step_stats *st, row_inertia *memo) {
  double *pk = P + PK * i;
  const row_inertia *in = inertia_of(m, memo, a->r[i], a->mat[i]);
  double im = in->im;
  double *v = pk + PK_VP;
  v[0] = a->vx[i] + half_prev * a->fx[i] * im;
  v[1] = a->vy[i] + half_prev * a->fy[i] * im;
  v[2] = a->vz[i] + half_prev * a->fz[i] * im;
  if (rot) {
    double ii = in->ii;
    v[3] = a->wx[i] + half_prev * a->tx[i] * ii;
    v[4] = a->wy[i] + half_prev * a->ty[i] * ii;
    v[5] = a->wz[i] + half_prev * a->tz[i] * ii;
  } else
    v[3] = v[4] = v[5] = 0.0;
  return row_prepare(m, a, i, P, F, st, in->m);
}

/* The rest of particle_prepare, with the predicted velocity and spin already
 * in the packed row; mi is its mass (sd_dem_mass). */
static inline double row_prepare(const sd_dem_model *m, const sd_dem_arrays *a, size_t i, double *P,
                                 double *F, step_stats *st, double mi) {
  double *pk = P + PK * i, *fk = F + FK * i;
  double ri = a->r[i];
  pk[0] = a->x[i];
  pk[1] = a->y[i];
  pk[2] = a->z[i];
  pk[3] = ri;
  /* the half-step velocity and spin (the last drift), which the eight- and
   * four-pair loops read with the row for the springs' slip */
  pk[PK_W] = a->wx ? a->wx[i] : 0.0;
  pk[PK_W + 1] = a->wy ? a->wy[i] : 0.0;
  pk[PK_W + 2] = a->wz ? a->wz[i] : 0.0;
  pk[7] = a->vx[i];
  pk[PK_VP + 6] = a->vy[i];
  pk[PK_VP + 7] = a->vz[i];
  const double *v = pk + PK_VP;
  /* scalars, not arrays: arrays stay on the stack and their reload as one
   * 16-byte load after two 8-byte stores stalls (no store forwarding) */
  double f0 = mi * m->gravity[0], f1 = mi * m->gravity[1], f2 = mi * m->gravity[2];
  double t0 = 0.0, t1 = 0.0, t2 = 0.0;
  double wall_e = 0.0;
  double pos[3] = {pk[0], pk[1], pk[2]};
  for (int ax = 0; ax < 3; ax++) {
    if (!m->wall[ax])
      continue;
    for (int side = 0; side < 2; side++) {
      double delta = ri - wall_gap(m, pos, ax, side);
      double towards = side == 0 ? -v[ax] : v[ax]; /* closing speed on the wall */
      if (!(delta > 0.0)) {
        note_wall_approach(st, delta, towards);
        continue;
      }
      double nv[3] = {0.0, 0.0, 0.0};
      nv[ax] = side == 0 ? -1.0 : 1.0; /* from the particle towards the wall */
      double vr[3] = {v[0], v[1], v[2]};
      double li = ri - delta;
      if (m->rotation) {
        double w[3] = {li * v[3], li * v[4], li * v[5]}, wn[3];
        cross(w, nv, wn);
        vr[0] += wn[0];
        vr[1] += wn[1];
        vr[2] += wn[2];
      }
      const sd_dem_coef *c = &m->wall_coef[a->mat[i]];
      contact_consts k;
      contact_consts_set(m, c, ri, mi, &k);
      double fw[3], fn, en;
      /* wall friction without history: the spring term is omitted and the
       * viscous tangential force is capped by Coulomb */
      wall_e += contact_force(m, &k, delta, nv, vr, NULL, NULL, fw, &fn, &en);
      note_wall_contact(st, delta, ri, towards, en, mi);
      if (m->tangential && c->mu > 0.0) {
        double vn = vr[0] * nv[0] + vr[1] * nv[1] + vr[2] * nv[2];
        double vt[3] = {vr[0] - vn * nv[0], vr[1] - vn * nv[1], vr[2] - vn * nv[2]};
        double vtm = sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]);
        if (vtm > 0.0) {
          double kt = m->law == SD_DEM_HERTZ ? 8.0 * c->g_star * sqrt(ri * delta)
                                             : m->linear_kt_ratio * m->linear_k;
          double etat = m->law == SD_DEM_HERTZ ? fmax(c->alpha, 0.5) * sqrt(mi * kt)
                                               : m->linear_c * sqrt(m->linear_kt_ratio);
          double ftm = fmin(etat * vtm, c->mu * fn);
          double ft[3] = {-ftm * vt[0] / vtm, -ftm * vt[1] / vtm, -ftm * vt[2] / vtm};
          double tq[3];
          cross(nv, ft, tq);
          for (int c3 = 0; c3 < 3; c3++)
            fw[c3] += ft[c3];
          t0 += li * tq[0];
          t1 += li * tq[1];
          t2 += li * tq[2];
        }
      }
      f0 += fw[0];
      f1 += fw[1];
      f2 += fw[2];
    }
  }
  if (m->blade) {
    /* closest point of the plate: (blade_x, y, max(z, blade_z)) */
    double ez = pos[2] > m->blade_z ? pos[2] : m->blade_z;
    double dx = pos[0] - m->blade_x, dz = pos[2] - ez;
    double dist2 = dx * dx + dz * dz;
    if (dist2 < ri * ri && dist2 > 0.0) {
      double dist = sqrt(dist2);
      double nv[3] = {-dx / dist, 0.0, -dz / dist}; /* from the grain to the plate */
      double vr[3] = {v[0] - m->blade_v, v[1], v[2]};
      const sd_dem_coef *c = &m->wall_coef[a->mat[i]];
      contact_consts k;
      contact_consts_set(m, c, ri, mi, &k);
      double fb[3], fn, en;
      wall_e += contact_force(m, &k, ri - dist, nv, vr, NULL, NULL, fb, &fn, &en);
      st->contacts++;
      double vn = vr[0] * nv[0] + vr[1] * nv[1] + vr[2] * nv[2];
      double v2 = vn * vn + 2.0 * en / mi;
      if (v2 > st->v_eq2)
        st->v_eq2 = v2;
      f0 += fb[0];
      f1 += fb[1];
      f2 += fb[2];
    }
  }
  fk[0] = f0;
  fk[1] = f1;
  fk[2] = f2;
  fk[3] = t0;
  fk[4] = t1;
  fk[5] = t2;
  return wall_e;
}

/* Pass 1 for row i: what a coasting row needs, or its packed row; a coasting
 * row found on a wall after all is taken out of free flight (*breaks). */
static inline double prepare_row(const sd_dem_model *m, sd_dem_arrays *a, size_t i,
                                 double half_prev, int rot, double *P, double *F, step_stats *st,
                                 size_t *breaks, row_inertia *memo) {
  if (a->coast && a->coast[i]) {
    if (!coast_prepare(m, a, i, half_prev, a->r[i], inertia_of(m, memo, a->r[i], a->mat[i])->im,
                       st))
      return 0.0;
    a->coast[i] = 0;
    ++*breaks;
  }
  return particle_prepare(m, a, i, half_prev, rot, P, F, st, memo);
}

static inline void stats_merge(step_stats *into, const step_stats *from) {
  if (from->max_ov > into->max_ov)
    into->max_ov = from->max_ov;
  if (from->v_eq2 > into->v_eq2)
    into->v_eq2 = from->v_eq2;
  if (from->approach_v > into->approach_v)
    into->approach_v = from->approach_v;
  if (from->approach_t < into->approach_t)
    into->approach_t = from->approach_t;
  for (int k = 0; k < SD_DEM_CLOSING_BINS; k++)
    if (from->closing_t[k] < into->closing_t[k])
      into->closing_t[k] = from->closing_t[k];
  into->contacts += from->contacts;
}

/* A pair's result o (force on i, torque on i, torque on j) added into the
 * accumulators of i, and of j. */
static inline void add_on_i(double *F, size_t i, const double o[9], int rot) {
  double *fi = F + FK * i;
  fi[0] += o[0];
  fi[1] += o[1];
  fi[2] += o[2];
  if (rot) {
    fi[3] += o[3];
    fi[4] += o[4];
    fi[5] += o[5];
  }
}

static inline void add_on_j(double *F, size_t j, const double o[9], int rot) {
  double *fj = F + FK * j;
  fj[0] -= o[0];
  fj[1] -= o[1];
  fj[2] -= o[2];
  if (rot) {
    fj[3] += o[6];
    fj[4] += o[7];
    fj[5] += o[8];
  }
}

static inline void add_pair(double *F, size_t i, size_t j, const double o[9], int rot) {
  add_on_i(F, i, o, rot);
  add_on_j(F, j, o, rot);
}

/* The pair slots pf (9 per pair) of pairs [0, np) added into the accumulators
 * of rows [r0, r1) only, in list order: what add_pair does to those rows. */
static void add_pairs_to_rows(double *F, const slsdem_pair *pairs, const double *pf, size_t np,
                              size_t r0, size_t r1, int rot) {
  for (size_t q = 0; q < np; q++) {
    size_t i = (size_t)pairs[q].i, j = (size_t)pairs[q].j;
    if (i >= r0 && i < r1)
      add_on_i(F, i, pf + 9 * q, rot);
    if (j >= r0 && j < r1)
      add_on_j(F, j, pf + 9 * q, rot);
  }
}

/* The Hertz pair loop in blocks: a scalar gather of the pairs in contact into
 * structure-of-arrays rows, the contact law over the block as a loop the
 * compiler vectorises (no branches: selects), and a scalar scatter in list
 * order. The arithmetic is the same, operation for operation, whatever the
 * vector width, so results do not depend on the instruction set chosen at run
 * time (contraction into fused multiply-adds is off in this file). */
enum { CB = 64 };

/* rows per chunk of the finishing pass (its sums are added by chunk: part of
 * the report's bits), pairs per chunk of the threaded pair loop */
enum { ROW_CHUNK = 1024, PAIR_CHUNK = 2048 };
/* rows per block of the threads' own rows (sd_dem_owned), as a shift: 128,
 * finer than a chunk, so that the pairs can be split evenly (ranges of
 * 1024-row chunks were 5.5 % apart in time over stage 1 of the thesis bed: its
 * pairs lie in a few chunks of low rows) */
enum { OWNER_SHIFT = SD_DEM_OWNER_SHIFT };

/* How many listed pairs ahead the pair loop asks for the partner's packed
 * row: the rows i follow the list's order, which the hardware prefetcher
 * sees, but the partners j are spread over the bed. */
enum { PREFETCH_AHEAD = 16 };

/* The fewest lanes in contact for which a group of the eight-pair (four-pair)
 * loop takes the contact law in registers instead of the block
 * (pairs_lanes.h); a build may set others (-DSD_DEM_DIRECT8=N) to measure. */
#ifndef SD_DEM_DIRECT8
#define SD_DEM_DIRECT8 5
#endif
#ifndef SD_DEM_DIRECT4
#define SD_DEM_DIRECT4 3
#endif

typedef struct contact_block {
  int n;
  size_t q[CB], i[CB], j[CB];
  unsigned char side[CB]; /* 1: add the result into i, 2: into j (3: both) */
  unsigned char rate[CB]; /* multi-rate steps: 1 fast in the last step, 2 fast in this one */
  /* in */
  double dx[CB], dy[CB], dz[CB], d2[CB], ri[CB], rj[CB];
  double kn[CB], cn[CB], kt[CB], ct[CB], mu[CB], ms[CB];
  double v[3][CB], wi[3][CB], wj[3][CB]; /* predicted v_i - v_j, spins of i and j */
  double u[3][CB], ui[3][CB], uj[3][CB]; /* the same at the half step (slip) */
  double hx[CB], hy[CB], hz[CB];         /* tangential spring, in and out */
  /* out */
  double fx[CB], fy[CB], fz[CB]; /* on i */
  double tix[CB], tiy[CB], tiz[CB], tjx[CB], tjy[CB], tjz[CB];
  double e[CB], veq2[CB], ov[CB];
} contact_block;

/* The contact law for a double per contact (contact_law.h). */
#define CL_LAW contact_law_1
#define CL_TARGET
#define CL_T double
#define CL_MASK int
#define CL_ADD(x, y) ((x) + (y))
#define CL_SUB(x, y) ((x) - (y))
#define CL_MUL(x, y) ((x) * (y))
#define CL_DIV(x, y) ((x) / (y))
#define CL_SQRT(x) sqrt(x)
#define CL_NEG(x) (-(x))
#define CL_C(x) (x)
#define CL_LT(x, y) ((x) < (y))
#define CL_GT(x, y) ((x) > (y))
#define CL_AND(p, q) ((p) && (q))
#define CL_IF(flag, p) ((flag) && (p))
#define CL_SEL(p, yes, no) ((p) ? (yes) : (no))
#define CL_ANY(p) 1
#include "contact_law.h"

/* clang does not vectorise this loop (gcc, the Release compiler, does): its
 * report that the simd request failed is a remark on speed, not on the code */
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpass-failed"
#endif
static inline __attribute__((always_inline)) void
contact_block_body(contact_block *restrict b, int clamp, int rot, int hist_on, double dt_hist) {
  const int n = b->n;
  /* no omp simd: it would make the law's slot arrays per-lane arrays, which
   * gcc 12 does not vectorise; after inlining they are plain values, and the
   * loop vectorises on its own (restrict) */
  for (int k = 0; k < n; k++) {
    double in[CL_IN_COUNT], out[CL_OUT_COUNT];
    in[CL_IN_DX] = b->dx[k];
    in[CL_IN_DY] = b->dy[k];
    in[CL_IN_DZ] = b->dz[k];
    in[CL_IN_D2] = b->d2[k];
    in[CL_IN_RI] = b->ri[k];
    in[CL_IN_RJ] = b->rj[k];
    in[CL_IN_KN] = b->kn[k];
    in[CL_IN_CN] = b->cn[k];
    in[CL_IN_KT] = b->kt[k];
    in[CL_IN_CT] = b->ct[k];
    in[CL_IN_MU] = b->mu[k];
    in[CL_IN_MS] = b->ms[k];
    for (int c = 0; c < 3; c++) {
      in[CL_IN_V + c] = b->v[c][k];
      in[CL_IN_WI + c] = b->wi[c][k];
      in[CL_IN_WJ + c] = b->wj[c][k];
      in[CL_IN_U + c] = b->u[c][k];
      in[CL_IN_UI + c] = b->ui[c][k];
      in[CL_IN_UJ + c] = b->uj[c][k];
    }
    in[CL_IN_H] = b->hx[k];
    in[CL_IN_H + 1] = b->hy[k];
    in[CL_IN_H + 2] = b->hz[k];
    contact_law_1(in, out, clamp, rot, hist_on, dt_hist);
    if (hist_on) {
      b->hx[k] = out[CL_OUT_H];
      b->hy[k] = out[CL_OUT_H + 1];
      b->hz[k] = out[CL_OUT_H + 2];
    }
    b->fx[k] = out[CL_OUT_F];
    b->fy[k] = out[CL_OUT_F + 1];
    b->fz[k] = out[CL_OUT_F + 2];
    if (rot) {
      b->tix[k] = out[CL_OUT_TI];
      b->tiy[k] = out[CL_OUT_TI + 1];
      b->tiz[k] = out[CL_OUT_TI + 2];
      b->tjx[k] = out[CL_OUT_TJ];
      b->tjy[k] = out[CL_OUT_TJ + 1];
      b->tjz[k] = out[CL_OUT_TJ + 2];
    }
    b->e[k] = out[CL_OUT_E];
    b->veq2[k] = out[CL_OUT_VEQ2];
    b->ov[k] = out[CL_OUT_OV];
  }
}

#if defined(__clang__)
#pragma clang diagnostic pop
#endif

/* The loop selects between values it computes on both arms. Under gcc's
 * default -ftrapping-math the arm not taken may not be computed (it could
 * raise a floating-point exception), so gcc keeps the branch and vectorises
 * the loop only with AVX-512's masks. no-trapping-math changes no value: it
 * lets the compiler evaluate both arms. (clang's default already does.) */
#if defined(__GNUC__) && !defined(__clang__)
#define SD_DEM_NO_TRAPPING_MATH __attribute__((optimize("no-trapping-math")))
#else
#define SD_DEM_NO_TRAPPING_MATH
#endif

/* One body per combination of the flags that select code in the loop, so
 * that the loop has no control flow left: with it, gcc vectorised the loop
 * only with AVX-512, and the baseline and AVX2 paths ran one contact at a
 * time. clamp is a select and stays a flag. */
#define CONTACT_BLOCK_VARIANTS(b, clamp, rot, hist_on, dt_hist)                                    \
  do {                                                                                             \
    if ((rot) && (hist_on))                                                                        \
      contact_block_body(b, clamp, 1, 1, dt_hist);                                                 \
    else if (rot)                                                                                  \
      contact_block_body(b, clamp, 1, 0, dt_hist);                                                 \
    else if (hist_on)                                                                              \
      contact_block_body(b, clamp, 0, 1, dt_hist);                                                 \
    else                                                                                           \
      contact_block_body(b, clamp, 0, 0, dt_hist);                                                 \
  } while (0)

SD_DEM_NO_TRAPPING_MATH static void contact_block_default(contact_block *b, int clamp, int rot,
                                                          int hist_on, double dt_hist) {
  CONTACT_BLOCK_VARIANTS(b, clamp, rot, hist_on, dt_hist);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SD_DEM_DISPATCH 1
__attribute__((target("avx2"))) SD_DEM_NO_TRAPPING_MATH static void
contact_block_avx2(contact_block *b, int clamp, int rot, int hist_on, double dt_hist) {
  CONTACT_BLOCK_VARIANTS(b, clamp, rot, hist_on, dt_hist);
}
__attribute__((target("avx512f,avx512dq"))) static void
contact_block_avx512(contact_block *b, int clamp, int rot, int hist_on, double dt_hist) {
  CONTACT_BLOCK_VARIANTS(b, clamp, rot, hist_on, dt_hist);
}
#endif

typedef void (*contact_block_fn)(contact_block *, int, int, int, double);

int sd_dem_simd_supported(int simd) {
  if (simd == SD_DEM_SIMD_AUTO || simd == SD_DEM_SIMD_BASELINE)
    return 1;
#ifdef SD_DEM_DISPATCH
  __builtin_cpu_init();
  if (simd == SD_DEM_SIMD_AVX2)
    return __builtin_cpu_supports("avx2") != 0;
  if (simd == SD_DEM_SIMD_AVX512)
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
#endif
  return 0;
}

/* The kernel for the model's choice (the module refuses a choice this CPU
 * lacks; a caller that did not ask gets the widest). */
static contact_block_fn contact_block_select(const sd_dem_model *m) {
  int want = m->simd;
  if (want == SD_DEM_SIMD_BASELINE || !sd_dem_simd_supported(want))
    return contact_block_default;
#ifdef SD_DEM_DISPATCH
  if (want == SD_DEM_SIMD_AVX512 ||
      (want == SD_DEM_SIMD_AUTO && sd_dem_simd_supported(SD_DEM_SIMD_AVX512)))
    return contact_block_avx512;
  if (want == SD_DEM_SIMD_AVX2 ||
      (want == SD_DEM_SIMD_AUTO && sd_dem_simd_supported(SD_DEM_SIMD_AVX2)))
    return contact_block_avx2;
#endif
  return contact_block_default;
}

/* Multi-rate steps (sd_dem_step_rates): what the pair loop and the passes
 * need to split the forces by rate and to classify the next step. A pair is
 * fast in a step when both its rows are fine in it. */
typedef struct rate_ctx {
  const uint8_t *prev, *now; /* per row: fine in the last step, in this one */
  uint8_t *mark;             /* per row: fine in the next step (set here) */
  /* per row (FK): the part of its force fast in the last step, in this one */
  double *acc_prev, *acc_now;
  double v_thr, v_thr2;       /* a contact or closing pair faster than this is fast next step */
  double gap_time;            /* and a closing pair whose gap closes within this */
  double hist_ratio;          /* h / dt of the last step: the slip of its fast pairs */
  double *const *mean_motion; /* sd_dem_rates.mean_motion */
  step_stats *fast;           /* the stats of fast pairs and fine rows (st: the slow ones) */
  uint64_t *fast_pairs;       /* listed pairs fast in this step, in list order (4 q + both sides) */
  size_t n_fast;
  int marks_only; /* the fine sub-steps' pair loop: no classes, no accumulators, only marks */
} rate_ctx;

/* A contact of speed^2 v_eq2, or a pair closing at dot / d (d^2 = d2) across
 * gap d - rs, that the next step must take at the fine rate. */
static inline int rate_contact_fast(const rate_ctx *mr, double v_eq2) { return v_eq2 > mr->v_thr2; }

static inline int rate_closing_fast(const rate_ctx *mr, double dot, double d2, double rs) {
  if (!(dot > 0.0) || !(dot * dot > mr->v_thr2 * d2))
    return 0;
  double d = sqrt(d2);
  return (d - rs) * d < mr->gap_time * dot;
}

/* Adds a pair's result o on row r (on_i: as its i, else as its j) into the
 * rate accumulators whose class the pair has (rate: 1 fast last step, 2 now). */
static inline void rate_add(const rate_ctx *mr, size_t r, unsigned rate, const double o[9],
                            int on_i, int rot) {
  if (on_i) {
    if (rate & 1u)
      add_on_i(mr->acc_prev, r, o, rot);
    if (rate & 2u)
      add_on_i(mr->acc_now, r, o, rot);
  } else {
    if (rate & 1u)
      add_on_j(mr->acc_prev, r, o, rot);
    if (rate & 2u)
      add_on_j(mr->acc_now, r, o, rot);
  }
}

/* Where the pair results go: summed into the particle accumulators in list
 * order (one thread, or each thread into its own rows: sd_dem_owned), or
 * stored in per-pair slots (threads). */
typedef struct pair_sink {
  double *F;       /* accumulate (NULL: slots) */
  double *pf, *pe; /* slots: 9 per pair, energy per pair (may be NULL) */
  double energy;   /* accumulated energy (F mode) */
  /* springs of pairs shared with another thread (side 1): written after the
   * pair loop, so that the other thread still reads the old one */
  size_t *defer_q;
  double *defer_h;
  size_t n_defer;
  /* owner mode: the partners of shared entries from their ghosts (NULL: from
   * the rows), entry_slot[e] the slot of entry e's partner */
  const double *ghost;
  const size_t *entry_slot;
  /* owner mode: each entry's rows (sd_dem_owned.entry_pairs), which the
   * eight-pair loop reads; the scalar loop takes them through the entry's q */
  const slsdem_pair *entry_pairs;
  /* the eight- and four-pair loops and their scatter: sum the energy (the
   * step's energies; else it stays 0) */
  int energies;
  /* one thread's list: which pairs to skip (sd_dem_scratch.skip_bits), read
   * by the eight- and four-pair loops; NULL: from the rows' marks */
  const uint8_t *skip_bits;
} pair_sink;

/* The new spring of pair q: in place when this thread alone reads it (side
 * 3), deferred when it is shared and this thread owns its i (side 1), not at
 * all when the other thread owns it (side 2). */
static inline void spring_store(sd_dem_arrays *a, pair_sink *sink, size_t q, unsigned side,
                                double hx, double hy, double hz) {
  if (side == 3) {
    a->hx[q] = hx;
    a->hy[q] = hy;
    a->hz[q] = hz;
  } else if (side == 1) {
    size_t k = sink->n_defer++;
    sink->defer_q[k] = q;
    sink->defer_h[3 * k] = hx;
    sink->defer_h[3 * k + 1] = hy;
    sink->defer_h[3 * k + 2] = hz;
  }
}

static void block_flush(const sd_dem_model *m, contact_block *b, contact_block_fn fn,
                        sd_dem_arrays *a, int rot, int hist_on, double dt_hist, pair_sink *sink,
                        step_stats *st, const rate_ctx *mr) {
  if (b->n == 0)
    return;
  fn(b, m->clamp, rot, hist_on, dt_hist);
  long long counted = 0;
  for (int k = 0; k < b->n; k++) {
    size_t q = b->q[k];
    unsigned side = b->side[k];
    if (hist_on)
      spring_store(a, sink, q, side, b->hx[k], b->hy[k], b->hz[k]);
    counted += side & 1u; /* a shared pair counts once */
    step_stats *sp = st;
    if (mr) {
      if (b->rate[k] & 2u)
        sp = mr->fast;
      if (rate_contact_fast(mr, b->veq2[k]))
        mr->mark[b->i[k]] = mr->mark[b->j[k]] = 1;
    }
    if (b->veq2[k] > sp->v_eq2)
      sp->v_eq2 = b->veq2[k];
    if (b->ov[k] > sp->max_ov)
      sp->max_ov = b->ov[k];
    double o[9] = {b->fx[k],  b->fy[k],  b->fz[k],  b->tix[k], b->tiy[k],
                   b->tiz[k], b->tjx[k], b->tjy[k], b->tjz[k]};
    if (!rot)
      o[3] = o[4] = o[5] = o[6] = o[7] = o[8] = 0.0;
    if (mr && b->rate[k]) {
      rate_add(mr, b->i[k], b->rate[k], o, 1, rot);
      rate_add(mr, b->j[k], b->rate[k], o, 0, rot);
    }
    if (sink->F) {
      if (side & 1u) {
        add_on_i(sink->F, b->i[k], o, rot);
        sink->energy += b->e[k];
      }
      if (side & 2u)
        add_on_j(sink->F, b->j[k], o, rot);
    } else {
      for (int c = 0; c < 9; c++)
        sink->pf[9 * q + c] = o[c];
      if (sink->pe)
        sink->pe[q] = b->e[k];
    }
  }
  st->contacts += counted;
  b->n = 0;
}

/* Row k of a block: the pair's contact constants. */
static inline void block_consts(contact_block *b, int k, const contact_consts *c) {
  b->kn[k] = c->kn;
  b->cn[k] = c->cn;
  b->kt[k] = c->kt;
  b->ct[k] = c->ct;
  b->mu[k] = c->mu;
  b->ms[k] = c->m_star;
}

/* Row k of a block: relative velocity, and the spins of both (rot). */
static inline void gather_motion(double v[3][CB], double wi[3][CB], double wj[3][CB], int k,
                                 const double *vi, const double *vj, int rot) {
  for (int c = 0; c < 3; c++) {
    v[c][k] = vi[c] - vj[c];
    if (rot) {
      wi[c][k] = vi[3 + c];
      wj[c][k] = vj[3 + c];
    }
  }
}

/* The cost of the current owner block, kept in a register: an add to memory
 * per pair made each pair wait for the last one's store (a quarter of the
 * samples of a coasting pour on two threads). Sums of quarters are exact,
 * so the totals do not depend on the grouping. */
typedef struct block_tally {
  size_t block; /* SIZE_MAX: none yet */
  double sum;
} block_tally;

/* Counts an entry of side `side` of pair (i, j) for the owner block of its
 * own row: 1 for a pair whose rows are read, a quarter for a skip. */
static inline void tally_add(block_tally *t, double *block_cost, size_t i, size_t j, unsigned side,
                             int skip) {
  size_t c = ((side & 1u) ? i : j) >> OWNER_SHIFT;
  if (c != t->block) {
    if (t->block != SIZE_MAX)
      block_cost[t->block] += t->sum;
    t->block = c;
    t->sum = 0.0;
  }
  t->sum += skip ? 0.25 : 1.0;
}

static inline void tally_end(block_tally *t, double *block_cost) {
  if (t->block != SIZE_MAX)
    block_cost[t->block] += t->sum;
}

/* Pairs [q0, q1) of a Hertz model without rolling resistance, or with a
 * list the pairs list[q0..q1) (4 q + sides, sd_dem_owned). In slot mode the
 * caller has zeroed nothing: pairs not in contact get zero slots here. With
 * block_cost, each pair adds its cost to the owner block of the row it is
 * listed for (1 for a pair whose rows are read, a quarter for a skip). */
static size_t hertz_pairs(const sd_dem_model *m, sd_dem_arrays *a, const double *P,
                          const uint64_t *list, size_t q0, size_t q1, double dt_hist, int rot,
                          contact_block_fn fn, contact_block *b, pair_sink *sink, step_stats *st,
                          double *block_cost, rate_ctx *mr) {
  size_t skipped = 0;
  const int hist_on = a->hx != NULL;
  const uint8_t *coast = a->coast;
  const int32_t *frozen = a->frozen;
  pair_memo memo;
  memo_init(&memo);
  b->n = 0;
  block_tally tally = {SIZE_MAX, 0.0};
  for (size_t e = q0; e < q1; e++) {
    size_t q = list ? (size_t)(list[e] >> 2) : e;
    unsigned side = list ? (unsigned)(list[e] & 3u) : 3u;
    size_t i = (size_t)a->pairs[q].i, j = (size_t)a->pairs[q].j;
    if (e + PREFETCH_AHEAD < q1) { /* both lines of the row (PK = 16 doubles) */
      size_t qa = list ? (size_t)(list[e + PREFETCH_AHEAD] >> 2) : e + PREFETCH_AHEAD;
      const double *pa = P + PK * (size_t)a->pairs[qa].j;
      __builtin_prefetch(pa);
      __builtin_prefetch(pa + 8);
    }
    /* coasting: apart and not closing; both frozen: skipped. Nothing to add,
     * and the rows are not read (the flags are in small arrays) */
    int skip = (int)pair_skipped(coast, frozen, i, j);
    if (block_cost) /* for the threads' shares */
      tally_add(&tally, block_cost, i, j, side, skip);
    if (skip) {
      if (!sink->F) {
        for (int c = 0; c < 9; c++)
          sink->pf[9 * q + c] = 0.0;
        if (sink->pe)
          sink->pe[q] = 0.0;
      }
      skipped++;
      continue;
    }
    const double *pi = P + PK * i, *pj = P + PK * j;
    const double *ghost_i = NULL, *ghost_j = NULL; /* a partner's velocity and spin */
    if (sink->ghost && side != 3u) {
      const double *g = sink->ghost + SD_DEM_GHOST_DOUBLES * sink->entry_slot[e];
      if (side == 1u) {
        pj = g;
        ghost_j = g + PK;
      } else {
        pi = g;
        ghost_i = g + PK;
      }
    }
    double sep[3], d2 = row_separation(m, pi, pj, sep);
    double dx = sep[0], dy = sep[1], dz = sep[2];
    double ri = pi[3], rj = pj[3], rs = ri + rj;
    unsigned rate = 0;
    step_stats *sp = st;
    if (mr && !mr->marks_only) {
      rate = (unsigned)(mr->prev[i] & mr->prev[j]) | (unsigned)(mr->now[i] & mr->now[j]) << 1;
      if (rate & 2u) {
        mr->fast_pairs[mr->n_fast++] = (uint64_t)q << 2 | 3u;
        sp = mr->fast;
      }
    }
    if (d2 >= rs * rs || d2 == 0.0) {
      if (!sink->F) {
        for (int c = 0; c < 9; c++)
          sink->pf[9 * q + c] = 0.0;
        if (sink->pe)
          sink->pe[q] = 0.0;
      }
      if (hist_on && d2 >= rs * rs) /* contact lost: spring released */
        spring_store(a, sink, q, side, 0.0, 0.0, 0.0);
      if (d2 > 0.0) {
        note_approach(sp, dx, dy, dz, d2, rs, pi + PK_VP, pj + PK_VP);
        if (mr) {
          const double *vi = pi + PK_VP, *vj = pj + PK_VP;
          double dot = dx * (vi[0] - vj[0]) + dy * (vi[1] - vj[1]) + dz * (vi[2] - vj[2]);
          if (rate_closing_fast(mr, dot, d2, rs))
            mr->mark[i] = mr->mark[j] = 1;
        }
      }
      continue;
    }
    (void)memo_consts(m, &memo, ri, rj, a->mat[i], a->mat[j]);
    int k = b->n++;
    b->q[k] = q;
    b->side[k] = (unsigned char)side;
    b->rate[k] = (unsigned char)rate;
    b->i[k] = i;
    b->j[k] = j;
    b->dx[k] = dx;
    b->dy[k] = dy;
    b->dz[k] = dz;
    b->d2[k] = d2;
    b->ri[k] = ri;
    b->rj[k] = rj;
    block_consts(b, k, &memo.k);
    gather_motion(b->v, b->wi, b->wj, k, pi + PK_VP, pj + PK_VP, rot);
    if (hist_on) {
      b->hx[k] = a->hx[q];
      b->hy[k] = a->hy[q];
      b->hz[k] = a->hz[q];
      double ui[6], uj[6];
      if (ghost_i)
        memcpy(ui, ghost_i, sizeof ui);
      else
        half_step_motion(a, i, rot, ui);
      if (ghost_j)
        memcpy(uj, ghost_j, sizeof uj);
      else
        half_step_motion(a, j, rot, uj);
      if (rate & 1u) /* fast in the last step: it moved for h since, not dt */
        for (int c = 0; c < 6; c++) {
          ui[c] *= mr->hist_ratio;
          uj[c] *= mr->hist_ratio;
        }
      else if (mr &&
               !mr->marks_only) /* slow there: a fine row moved at its mean over its sub-steps */
        for (int c = 0; c < 6; c++) {
          if (mr->prev[i])
            ui[c] = mr->mean_motion[c][i];
          if (mr->prev[j])
            uj[c] = mr->mean_motion[c][j];
        }
      gather_motion(b->u, b->ui, b->uj, k, ui, uj, rot);
    }
    if (b->n == CB)
      block_flush(m, b, fn, a, rot, hist_on, dt_hist, sink, st, mr);
  }
  block_flush(m, b, fn, a, rot, hist_on, dt_hist, sink, st, mr);
  if (block_cost)
    tally_end(&tally, block_cost);
  return q1 - q0 - skipped; /* the pairs whose rows were read */
}

/* What one moving row adds to the report's sums (returned by value, so that
 * the sums stay in registers: no store through the field pointers can alias
 * them). */
typedef struct row_sums {
  double ke, ke_spin, v2, drift2, gpe, fratio; /* the two energies summed in this order */
  int bad;
} row_sums;

/* Completes v_n of moving row i from its new force and torque fk[6], takes
 * its energies, then kicks and drifts it. pk: position (3), radius; in: its inertia. One
 * body for the full and the coasting pass, so both give the same bits. */
/* The report's sums over the moving rows, in row order. */
typedef struct pass_sums {
  double ke, vmax2, drift2, gpe, fratio;
  int bad;
} pass_sums;

static inline void sums_add(pass_sums *s, row_sums r) {
  s->ke += r.ke;
  s->ke += r.ke_spin;
  s->vmax2 = r.v2 > s->vmax2 ? r.v2 : s->vmax2;
  s->drift2 = r.drift2 > s->drift2 ? r.drift2 : s->drift2;
  s->gpe += r.gpe;
  s->fratio += r.fratio;
  s->bad |= r.bad;
}

/* The new force and torque of row i into its fields. */
static inline void store_force(sd_dem_arrays *a, size_t i, const double *fk, int rot) {
  a->fx[i] = fk[0];
  a->fy[i] = fk[1];
  a->fz[i] = fk[2];
  if (rot) {
    a->tx[i] = fk[3];
    a->ty[i] = fk[4];
    a->tz[i] = fk[5];
  }
}

static inline __attribute__((always_inline)) row_sums
kick_drift(const sd_dem_model *m, sd_dem_arrays *a, size_t i, const double *pk, const double *fk,
           const double *fk_close, const double *fk_open, double half_prev, double h, double dt,
           int rot, int energies, double g_norm, int store_f, int spin, const row_inertia *in) {
  /* fk is the force stored and weighed against the weight; fk_close completes
   * v_n and fk_open kicks it on (NULL: fk; multi-rate steps weigh the fast
   * part of the force differently in the two halves) */
  const double *fc = fk_close ? fk_close : fk, *fo = fk_open ? fk_open : fk;
  row_sums acc = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0};
  double mi = in->m, im = in->im;
  if (store_f)
    store_force(a, i, fk, rot);
  if (g_norm > 0.0 && !a->no_balance) {
    /* each grain counts at most 1: a few ringing rattlers do not outweigh a
     * static bed (min as a select: fmin is a library call here) */
    double q = sqrt(fk[0] * fk[0] + fk[1] * fk[1] + fk[2] * fk[2]) * im / g_norm;
    acc.fratio = q < 1.0 ? q : 1.0;
  }
  double vx = a->vx[i] + half_prev * fc[0] * im;
  double vy = a->vy[i] + half_prev * fc[1] * im;
  double vz = a->vz[i] + half_prev * fc[2] * im;
  double v2 = vx * vx + vy * vy + vz * vz;
  acc.ke = 0.5 * mi * v2;
  acc.v2 = v2;
  if (energies)
    acc.gpe = -mi * (m->gravity[0] * pk[0] + m->gravity[1] * pk[1] + m->gravity[2] * pk[2]);
  vx += h * fo[0] * im;
  vy += h * fo[1] * im;
  vz += h * fo[2] * im;
  a->vx[i] = vx;
  a->vy[i] = vy;
  a->vz[i] = vz;
  acc.drift2 = vx * vx + vy * vy + vz * vz;
  double p[3] = {pk[0] + dt * vx, pk[1] + dt * vy, pk[2] + dt * vz};
  for (int ax = 0; ax < 3; ax++)
    if (m->periodic[ax] && (p[ax] < m->lo[ax] || p[ax] >= m->hi[ax])) {
      p[ax] -= m->length[ax] * floor((p[ax] - m->lo[ax]) / m->length[ax]);
      if (p[ax] >= m->hi[ax]) /* rounding of a value just below lo */
        p[ax] = m->lo[ax];
    }
  a->x[i] = p[0];
  a->y[i] = p[1];
  a->z[i] = p[2];
  if (!isfinite(v2) || !isfinite(fk[0] + fk[1] + fk[2]))
    acc.bad = 1;
  if (rot) {
    /* without spin (no torque) the spin stays: w + 0 is w, but for the sign of a zero */
    double ri = pk[3], ii = spin ? in->ii : 0.0;
    double wx = a->wx[i], wy = a->wy[i], wz = a->wz[i];
    if (spin) {
      wx += half_prev * fc[3] * ii;
      wy += half_prev * fc[4] * ii;
      wz += half_prev * fc[5] * ii;
    }
    acc.ke_spin = 0.5 * mi * 0.4 * ri * ri * (wx * wx + wy * wy + wz * wz);
    if (spin) {
      a->wx[i] = wx + h * fo[3] * ii;
      a->wy[i] = wy + h * fo[4] * ii;
      a->wz[i] = wz + h * fo[5] * ii;
    }
  }
  return acc;
}

/* This thread's number in the enclosing parallel region, and the region's
 * team size (0 and 1 outside one). The shares are made for the threads asked
 * for; a runtime may grant fewer, so each thread takes the shares id,
 * id + team, ... and every share is done whatever the team. */
static inline size_t thread_id(void) {
#ifdef _OPENMP
  return (size_t)omp_get_thread_num();
#else
  return 0;
#endif
}

static inline size_t team_size(void) {
#ifdef _OPENMP
  return (size_t)omp_get_num_threads();
#else
  return 1;
#endif
}

/* work[] of nc chunks, kept from the last step when the chunk count is the
 * same (*filled_for == key), else set to 1 (equal work). Returns 0 or
 * SLSDEM_ERR_NOMEM. */
static int work_table(double **work, size_t *cap, size_t *filled_for, size_t nc, size_t key) {
  if (*cap < nc) {
    double *w = realloc(*work, (nc ? nc : 1) * sizeof *w);
    if (!w)
      return SLSDEM_ERR_NOMEM;
    *work = w;
    *cap = nc;
    *filled_for = (size_t)-1;
  }
  if (*filled_for != key) {
    for (size_t c = 0; c < nc; c++)
      (*work)[c] = 1.0;
    *filled_for = key;
  }
  return 0;
}

/* Bounds of nt contiguous ranges of the chunks [0, nc) with about equal
 * sums of work[] (bounds[0] = 0, bounds[nt] = nc). Contiguous, not dealt out
 * in turn: each core then keeps finding in its cache the rows it wrote in the
 * last pass (dealing chunks out in turn balanced the work but ran far
 * slower). */
static void split_work(const double *work, size_t nc, size_t nt, size_t *bounds) {
  double total = 0.0;
  for (size_t c = 0; c < nc; c++)
    total += work[c];
  bounds[0] = 0;
  double prefix = 0.0;
  size_t c = 0;
  for (size_t t = 1; t < nt; t++) {
    double goal = total * (double)t / (double)nt;
    while (c < nc && prefix + 0.5 * work[c] < goal)
      prefix += work[c++];
    bounds[t] = c;
  }
  bounds[nt] = nc;
}

/* The end of row chunk c of n rows. */
static inline size_t chunk_end(size_t c, size_t n) {
  return (c + 1) * ROW_CHUNK < n ? (c + 1) * ROW_CHUNK : n;
}

/* Seconds on a clock shared by the threads (for their shares and the
 * balance metrics only: the results never depend on it). Without OpenMP the
 * shares are run one after the other, and still timed, so that the splits
 * and metrics behave the same. */
static inline double wall_seconds(void) {
#ifdef _OPENMP
  return omp_get_wtime();
#else
  struct timespec ts;
  if (timespec_get(&ts, TIME_UTC) != TIME_UTC)
    return 0.0;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
#endif
}

/* Grows *p to hold at least n items of size bytes (contents not kept). */
static int room(void **p, size_t n, size_t size) {
  void *q = realloc(*p, (n ? n : 1) * size);
  if (!q)
    return SLSDEM_ERR_NOMEM;
  *p = q;
  return 0;
}

/* Adds the slowest of the nt ranges' times and their mean to the sums of
 * a balance metric (sd_dem_owned). */
static void add_balance(const double *seconds, size_t nt, double *slowest_sum, double *mean_sum) {
  double slowest = 0.0, sum = 0.0;
  for (size_t t = 0; t < nt; t++) {
    slowest = seconds[t] > slowest ? seconds[t] : slowest;
    sum += seconds[t];
  }
  *slowest_sum += slowest;
  *mean_sum += sum / (double)nt;
}

/* Steps after which a split is made again from the times its steps
 * measured, also within one pair list: soon after a guess from the pair
 * counts, and then every RESPLIT_STEPS (a settled bed keeps a list for ~900
 * steps; the first steps after a restart or an insertion run on cold caches
 * and fresh pages, so 8 steps alone made a split 11 % out of balance). */
enum { PRIOR_STEPS = 8, RESPLIT_STEPS = 256 };

/* The ghosts of the lists just made (sd_dem_owned): every row that an entry
 * of a thread that does not own it reads (the partner of a side 1 or side 2
 * entry) gets a slot, in row order, and each such entry the slot of its
 * partner. Returns 0 or SLSDEM_ERR_NOMEM. */
static int ghost_slots(sd_dem_owned *o, const sd_dem_arrays *a, size_t nt) {
  size_t n = a->n, n_entries = o->start[nt];
  size_t *slot_of = malloc((n ? n : 1) * sizeof *slot_of);
  if (!slot_of)
    return SLSDEM_ERR_NOMEM;
  for (size_t r = 0; r < n; r++)
    slot_of[r] = SIZE_MAX;
  for (size_t e = 0; e < n_entries; e++) {
    unsigned side = (unsigned)(o->entries[e] & 3u);
    if (side == 3u)
      continue;
    size_t q = (size_t)(o->entries[e] >> 2);
    slot_of[(size_t)(side == 1u ? a->pairs[q].j : a->pairs[q].i)] = 0;
  }
  size_t ng = 0;
  for (size_t r = 0; r < n; r++)
    ng += slot_of[r] == 0;
  if (o->cap_ghosts < ng) {
    /* the ghosts aligned as the packed rows: the eight-pair loop reads both
     * as whole cache lines (their old contents are never read again) */
    void *g = NULL;
    if (room((void **)&o->ghost_rows, ng, sizeof(size_t)) ||
        posix_memalign(&g, 128, (ng ? ng : 1) * SD_DEM_GHOST_DOUBLES * sizeof(double)) != 0) {
      o->cap_ghosts = 0;
      free(slot_of);
      return SLSDEM_ERR_NOMEM;
    }
    free(o->ghost);
    o->ghost = g;
    o->cap_ghosts = ng;
  }
  ng = 0;
  for (size_t r = 0; r < n; r++)
    if (slot_of[r] == 0) {
      o->ghost_rows[ng] = r;
      slot_of[r] = ng++;
    }
  o->n_ghosts = ng;
  for (size_t e = 0; e < n_entries; e++) {
    unsigned side = (unsigned)(o->entries[e] & 3u);
    size_t q = (size_t)(o->entries[e] >> 2);
    o->entry_slot[e] =
        side == 3u ? 0 : slot_of[(size_t)(side == 1u ? a->pairs[q].j : a->pairs[q].i)];
  }
  free(slot_of);
  return 0;
}

/* Copies the ghosts of rows [r0, r1) (just finished by this thread) from the
 * packed rows and the velocity and spin fields: what the next step's pair
 * pass reads of them. */
static void pack_ghosts(sd_dem_owned *o, const sd_dem_arrays *a, const double *P, size_t r0,
                        size_t r1, int rot) {
  const size_t *rows = o->ghost_rows;
  size_t lo = 0, hi = o->n_ghosts;
  while (lo < hi) { /* the first slot at or after row r0 */
    size_t mid = lo + (hi - lo) / 2;
    if (rows[mid] < r0)
      lo = mid + 1;
    else
      hi = mid;
  }
  for (size_t g = lo; g < o->n_ghosts && rows[g] < r1; g++) {
    size_t r = rows[g];
    double *out = o->ghost + SD_DEM_GHOST_DOUBLES * g;
    memcpy(out, P + PK * r, PK * sizeof *out);
    half_step_motion(a, r, rot, out + PK);
  }
}

/* The threads' own rows and pairs for this pair list (sd_dem_owned), made
 * when the list, the rows or the thread count changed, and again after
 * PRIOR_STEPS (a guessed split) or RESPLIT_STEPS steps: the rows split into
 * nt contiguous ranges of owner blocks of equal pair time (block_pair_cost,
 * summed over the steps since the last split), then each pair listed, in
 * list order, for the thread of its i and for the thread of its j. Returns 0
 * or SLSDEM_ERR_NOMEM. */
static int owned_lists(sd_dem_scratch *s, const sd_dem_arrays *a, size_t nt, int ghosts) {
  sd_dem_owned *o = &s->owned;
  size_t n = a->n, np = a->n_pairs;
  const size_t n_blocks = (n + ((size_t)1 << OWNER_SHIFT) - 1) >> OWNER_SHIFT;
  if (o->version == a->pairs_version && o->n == n && o->np == np && o->threads == nt &&
      o->split_steps < (o->from_prior ? PRIOR_STEPS : RESPLIT_STEPS))
    return 0;
  o->version = 0; /* until complete */
  if (o->cap_threads < nt + 1) {
    if (room((void **)&o->bounds, nt + 1, sizeof(size_t)) ||
        room((void **)&o->start, nt + 1, sizeof(size_t)) ||
        room((void **)&o->defer_start, nt + 1, sizeof(size_t)) ||
        room((void **)&o->defer_n, nt + 1, sizeof(size_t)) ||
        room((void **)&o->pair_seconds, nt + 1, sizeof(double)) ||
        room((void **)&o->share_cost, nt + 1, sizeof(double)) ||
        room((void **)&o->finish_seconds, nt + 1, sizeof(double)))
      return SLSDEM_ERR_NOMEM;
    o->cap_threads = nt + 1;
  }
  if (o->cap_blocks < n_blocks) {
    if (room((void **)&o->block_pair_cost, n_blocks, sizeof(double)) ||
        room((void **)&o->block_step_cost, n_blocks, sizeof(double)))
      return SLSDEM_ERR_NOMEM;
    o->cap_blocks = n_blocks;
    o->n = 0;
  }
  double *cost = o->block_pair_cost, measured = 0.0;
  if (o->n == n)
    for (size_t c = 0; c < n_blocks; c++)
      measured += cost[c];
  o->from_prior = o->n != n || !(measured > 0.0);
  if (o->from_prior) {
    /* other rows, or nothing measured yet: each block's count of pair ends
     * stands for its time (rows split evenly instead left one thread ~20
     * times the pair time of the other in the pour, as the grains low in
     * the box have the contacts) */
    for (size_t c = 0; c < n_blocks; c++)
      cost[c] = 0.0;
    for (size_t q = 0; q < np; q++) {
      cost[(size_t)a->pairs[q].i >> OWNER_SHIFT] += 1.0;
      cost[(size_t)a->pairs[q].j >> OWNER_SHIFT] += 1.0;
    }
  }
  split_work(cost, n_blocks, nt, o->bounds);
  o->block_cost_max = 0.0;
  for (size_t t = 0; t < nt; t++) {
    o->share_cost[t] = 0.0;
    for (size_t c = o->bounds[t]; c < o->bounds[t + 1]; c++) {
      o->share_cost[t] += cost[c];
      o->block_cost_max = cost[c] > o->block_cost_max ? cost[c] : o->block_cost_max;
    }
  }
  /* the new split's costs are summed from its first step */
  for (size_t c = 0; c < n_blocks; c++)
    cost[c] = 0.0;
  o->split_steps = 0;
  size_t *owner = malloc((n_blocks ? n_blocks : 1) * sizeof *owner);
  if (!owner)
    return SLSDEM_ERR_NOMEM;
  for (size_t t = 0; t < nt; t++)
    for (size_t c = o->bounds[t]; c < o->bounds[t + 1]; c++)
      owner[c] = t;
  /* counts: entries and deferred springs per thread */
  for (size_t t = 0; t <= nt; t++)
    o->start[t] = o->defer_start[t] = 0;
  for (size_t q = 0; q < np; q++) {
    size_t ci = (size_t)a->pairs[q].i >> OWNER_SHIFT, cj = (size_t)a->pairs[q].j >> OWNER_SHIFT;
    size_t ti = owner[ci], tj = owner[cj];
    o->start[ti + 1]++;
    if (tj != ti) {
      o->start[tj + 1]++;
      o->defer_start[ti + 1]++;
    }
  }
  for (size_t t = 0; t < nt; t++) {
    o->start[t + 1] += o->start[t];
    o->defer_start[t + 1] += o->defer_start[t];
  }
  int rc = 0;
  if (o->cap_entries < o->start[nt]) {
    rc = room((void **)&o->entries, o->start[nt], sizeof(uint64_t));
    if (!rc)
      rc = room((void **)&o->entry_slot, o->start[nt], sizeof(size_t));
    if (!rc)
      rc = room((void **)&o->entry_pairs, o->start[nt], sizeof(slsdem_pair));
    o->cap_entries = rc ? 0 : o->start[nt];
  }
  if (!rc && o->cap_defer < o->defer_start[nt]) {
    rc = room((void **)&o->defer_q, o->defer_start[nt], sizeof(size_t));
    if (!rc)
      rc = room((void **)&o->defer_h, 3 * o->defer_start[nt], sizeof(double));
    o->cap_defer = rc ? 0 : o->defer_start[nt];
  }
  if (rc) {
    free(owner);
    return rc;
  }
  /* fill, in list order, with defer_n as the cursors */
  for (size_t t = 0; t < nt; t++)
    o->defer_n[t] = o->start[t];
  for (size_t q = 0; q < np; q++) {
    size_t ti = owner[(size_t)a->pairs[q].i >> OWNER_SHIFT];
    size_t tj = owner[(size_t)a->pairs[q].j >> OWNER_SHIFT];
    if (ti == tj) {
      o->entry_pairs[o->defer_n[ti]] = a->pairs[q];
      o->entries[o->defer_n[ti]++] = ((uint64_t)q << 2) | 3u;
    } else {
      o->entry_pairs[o->defer_n[ti]] = a->pairs[q];
      o->entries[o->defer_n[ti]++] = ((uint64_t)q << 2) | 1u;
      o->entry_pairs[o->defer_n[tj]] = a->pairs[q];
      o->entries[o->defer_n[tj]++] = ((uint64_t)q << 2) | 2u;
    }
  }
  for (size_t t = 0; t < nt; t++)
    o->defer_n[t] = 0;
  free(owner);
  o->n_ghosts = 0;
  if (ghosts && (rc = ghost_slots(o, a, nt)) != 0)
    return rc;
  o->made++;
  o->version = a->pairs_version;
  o->n = n;
  o->np = np;
  o->threads = nt;
  return 0;
}

/* What pass 3 adds up over a chunk of rows: the report's sums, and the
 * statistics of the next step's rows it prepares. */
typedef struct chunk_sums chunk_sums;
struct chunk_sums {
  pass_sums sum;
  step_stats pre;
  step_stats pre_fast; /* multi-rate steps: of the rows fine in the next step */
  double pre_wall_e;
  size_t pre_breaks, moving, coasting;
};

static void chunk_sums_init(chunk_sums *c) {
  memset(c, 0, sizeof *c);
  stats_init(&c->pre);
  stats_init(&c->pre_fast);
}

/* into += from, in the order the chunks are added */
static void chunk_sums_add(chunk_sums *into, const chunk_sums *from) {
  into->sum.ke += from->sum.ke;
  into->sum.vmax2 = from->sum.vmax2 > into->sum.vmax2 ? from->sum.vmax2 : into->sum.vmax2;
  into->sum.drift2 = from->sum.drift2 > into->sum.drift2 ? from->sum.drift2 : into->sum.drift2;
  into->sum.gpe += from->sum.gpe;
  into->sum.fratio += from->sum.fratio;
  into->sum.bad |= from->sum.bad;
  stats_merge(&into->pre, &from->pre);
  stats_merge(&into->pre_fast, &from->pre_fast);
  into->pre_wall_e += from->pre_wall_e;
  into->pre_breaks += from->pre_breaks;
  into->moving += from->moving;
  into->coasting += from->coasting;
}

/* The step's constants for pass 3. */
typedef struct finish_ctx {
  const sd_dem_model *m;
  sd_dem_arrays *a;
  double *P, *F;
  double half_prev, h, dt;
  int rot, energies;
  double g_norm;
  /* multi-rate steps (NULL: one rate): the rates, h / dt of the last step
   * and of this one, and this one's fine step */
  const rate_ctx *mr;
  double rho_prev, rho, dt_fine;
  double pre_horizon; /* of the walls noted for the next step (next_horizon) */
  int lanes; /* plain rows eight (finish8_avx512) or four (finish4_avx2) at a time; 0: one */
} finish_ctx;

/* What a prepared row's walls tell the next step's classes: a wall contact
 * or closing wall faster than the threshold makes the row fine. */
static inline void rate_wall_mark(const rate_ctx *mr, size_t i, const step_stats *w) {
  if (rate_contact_fast(mr, w->v_eq2) ||
      (w->approach_v > mr->v_thr && w->approach_t < mr->gap_time))
    mr->mark[i] = 1;
}

/* After row i was prepared for the next step (its walls' stats in *w, its
 * gravity and walls in F): its classes there (fine_prev: fine in the step
 * being finished, so in the next one's last step), its rate accumulators
 * set to its gravity and walls, its stats to the slow or the fast set. */
static inline void rate_prepared(const rate_ctx *mr, size_t i, const double *F, int fine_prev,
                                 const step_stats *w, step_stats *pre, step_stats *pre_fast) {
  rate_wall_mark(mr, i, w);
  int fine = mr->mark[i] != 0;
  stats_merge(fine ? pre_fast : pre, w);
  const double *f = F + FK * i;
  for (int c = 0; c < FK; c++) {
    if (fine_prev)
      mr->acc_prev[FK * i + c] = f[c];
    if (fine)
      mr->acc_now[FK * i + c] = f[c];
  }
}

#ifdef SD_DEM_DISPATCH
/* r[0..8) := its transpose, each r[k] eight doubles. */
__attribute__((target("avx512f,avx512dq"))) static inline void transpose8(__m512d r[8]) {
  __m512d t[8], u[8];
  for (int k = 0; k < 4; k++) {
    t[2 * k] = _mm512_unpacklo_pd(r[2 * k], r[2 * k + 1]);
    t[2 * k + 1] = _mm512_unpackhi_pd(r[2 * k], r[2 * k + 1]);
  }
  /* 128-bit lanes: (0 2 | 0 2) and (1 3 | 1 3) of pairs of the above */
  for (int k = 0; k < 2; k++)
    for (int h = 0; h < 2; h++) {
      u[4 * k + h] = _mm512_shuffle_f64x2(t[4 * k + h], t[4 * k + 2 + h], 0x88);
      u[4 * k + 2 + h] = _mm512_shuffle_f64x2(t[4 * k + h], t[4 * k + 2 + h], 0xdd);
    }
  for (int k = 0; k < 4; k++) {
    r[k] = _mm512_shuffle_f64x2(u[k], u[4 + k], 0x88);
    r[4 + k] = _mm512_shuffle_f64x2(u[k], u[4 + k], 0xdd);
  }
}

/* fpclass: NaN (quiet, signalling) and both infinities (an immediate) */
enum { FPCLASS_NONFINITE = 0x99 };

/* What a wide finishing pass (finish8_body, finish4_body) leaves to the
 * scalar code, lane k for row i0 + k: the sums finish_rows adds in row order
 * (sums_add), the rows in free flight (first: marked 1), frozen and touching
 * a wall, and the walls' approach to note. */
typedef struct lanes8 {
  double ke[8], ke_spin[8], v2[8], drift2[8], gpe[8], fratio[8];
  unsigned bad, flying, first, still, touch;
  unsigned walled; /* rows whose walls the lanes took (finish_lanes.h) */
  unsigned note[3][2];
  double overlap[3][2][8], speed[3][8];
  double wall_e[3][2][8]; /* the walled rows': elastic energy of each wall contact */
} lanes8;

/* The lanes' sums, row by row (sums_add; a frozen row adds only its
 * potential energy, -= m (g . x) as finish_rows: the same bits). */
static inline void lanes_sums(pass_sums *sum, const lanes8 *L, int nl, int frozen_lanes,
                              int energies) {
  for (int k = 0; k < nl; k++) {
    if (frozen_lanes && (L->still >> k & 1u)) {
      if (energies)
        sum->gpe += L->gpe[k];
      continue;
    }
    row_sums rs = {L->ke[k],     L->ke_spin[k],          L->v2[k], L->drift2[k], L->gpe[k],
                   L->fratio[k], (int)(L->bad >> k & 1u)};
    sums_add(sum, rs);
  }
}

/* Rows of the lanes in `wrap` off a periodic side: wrapped by the scalar
 * expression. */
static inline void lanes_wrap(const sd_dem_model *m, double *pos[3], unsigned wrap, int nl) {
  for (int k = 0; k < nl; k++)
    if (wrap >> k & 1u)
      for (int c = 0; c < 3; c++) {
        double x = pos[c][k];
        if (m->periodic[c] && (x < m->lo[c] || x >= m->hi[c])) {
          x -= m->length[c] * floor((x - m->lo[c]) / m->length[c]);
          if (x >= m->hi[c])
            x = m->lo[c];
          pos[c][k] = x;
        }
      }
}

/* Set bits of a lane mask (no call: the scalar build has no popcnt). */
static inline size_t lanes_count(unsigned x) {
  size_t c = 0;
  for (; x; x &= x - 1u)
    c++;
  return c;
}

/* The lanes' counts and marks; a row on a wall is prepared anew by the
 * scalar code (its walls noted there), or noted as row_prepare notes the
 * walls the lanes took; the others' walls are noted. Only the lanes with
 * something to do are visited, in lane order. */
static inline void lanes_finish(const sd_dem_model *m, sd_dem_arrays *a, size_t i0, int nl,
                                const lanes8 *L, double h, int rot, double *P, double *F,
                                row_inertia *memo, chunk_sums *out) {
  uint8_t *coast = a->coast ? a->coast + i0 : NULL;
  step_stats *pre = &out->pre;
  out->coasting += lanes_count(L->flying);
  out->moving += (size_t)nl - lanes_count(L->still);
  unsigned todo = L->first | L->touch | L->walled;
  for (int ax = 0; ax < 3; ax++)
    todo |= L->note[ax][0] | L->note[ax][1];
  todo &= (1u << nl) - 1u;
  for (; todo; todo &= todo - 1u) {
    const int k = __builtin_ctz(todo);
    size_t i = i0 + (size_t)k;
    if (L->first >> k & 1u)
      coast[k] = 2;
    if (L->touch >> k & 1u) {    /* the whole row anew, its walls noted there */
      if (L->flying >> k & 1u) { /* on a wall after all: the next step takes it in full */
        coast[k] = 0;
        out->pre_breaks++;
      }
      out->pre_wall_e += particle_prepare(m, a, i, h, rot, P, F, pre, memo);
      continue;
    }
    if (L->walled >> k & 1u) { /* row_prepare's notes of the walls the lanes took */
      const double ri = memo->r, mi = memo->m;
      double wall_e = 0.0;
      for (int ax = 0; ax < 3; ax++) {
        if (!m->wall[ax])
          continue;
        for (int side = 0; side < 2; side++) {
          double delta = L->overlap[ax][side][k];
          double towards = side == 0 ? -L->speed[ax][k] : L->speed[ax][k];
          if (!(delta > 0.0)) {
            note_wall_approach(pre, delta, towards);
            continue;
          }
          double en = L->wall_e[ax][side][k];
          wall_e += en;
          note_wall_contact(pre, delta, ri, towards, en, mi);
        }
      }
      out->pre_wall_e += wall_e;
      continue;
    }
    for (int ax = 0; ax < 3; ax++)
      for (int side = 0; side < 2; side++)
        if (m->wall[ax] && (L->note[ax][side] >> k & 1u))
          note_wall_approach(pre, L->overlap[ax][side][k],
                             side == 0 ? -L->speed[ax][k] : L->speed[ax][k]);
  }
}

/* The primitives of finish_lanes.h for eight lanes (AVX-512): masks are bits. */
#define SD_V8 __attribute__((target("avx512f,avx512dq"), always_inline)) static inline
SD_V8 __m512d v8_set1(double x) { return _mm512_set1_pd(x); }
SD_V8 __m512d v8_zero(void) { return _mm512_setzero_pd(); }
SD_V8 __m512d v8_add(__m512d x, __m512d y) { return _mm512_add_pd(x, y); }
SD_V8 __m512d v8_sub(__m512d x, __m512d y) { return _mm512_sub_pd(x, y); }
SD_V8 __m512d v8_mul(__m512d x, __m512d y) { return _mm512_mul_pd(x, y); }
SD_V8 __m512d v8_div(__m512d x, __m512d y) { return _mm512_div_pd(x, y); }
SD_V8 __m512d v8_sqrt(__m512d x) { return _mm512_sqrt_pd(x); }
SD_V8 __m512d v8_flip(__m512d x) { return _mm512_xor_pd(x, _mm512_set1_pd(-0.0)); }
SD_V8 __m512d v8_loadu(const double *p) { return _mm512_loadu_pd(p); }
SD_V8 void v8_storeu(double *p, __m512d x) { _mm512_storeu_pd(p, x); }
/* y in the lanes of bits, x in the others */
SD_V8 __m512d v8_blend(unsigned bits, __m512d x, __m512d y) {
  return _mm512_mask_blend_pd((__mmask8)bits, x, y);
}
SD_V8 void v8_maskstore(double *p, unsigned bits, __m512d x) {
  _mm512_mask_storeu_pd(p, (__mmask8)bits, x);
}
SD_V8 unsigned v8_nonfinite(__m512d x) { return _mm512_fpclass_pd_mask(x, FPCLASS_NONFINITE); }
/* the rows in free flight (coast != 0), marked 1, and frozen (not flying) */
SD_V8 void v8_flags(const sd_dem_arrays *a, size_t i0, int frozen_lanes, unsigned *flying,
                    unsigned *first, unsigned *still) {
  *flying = *first = *still = 0;
  if (a->coast) {
    __m128i c8 = _mm_loadl_epi64((const __m128i *)(const void *)(a->coast + i0));
    *flying = 0xffu & ~(unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(c8, _mm_setzero_si128()));
    *first = 0xffu & (unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(c8, _mm_set1_epi8(1)));
  }
  if (frozen_lanes) {
    __m256i z8 = _mm256_loadu_si256((const __m256i *)(const void *)(a->frozen + i0));
    *still = 0xffu & ~(unsigned)_mm256_movemask_ps(
                         _mm256_castsi256_ps(_mm256_cmpeq_epi32(z8, _mm256_setzero_si256())));
  }
  *still &= ~*flying;
}
/* fr[c]: component c of the force rows (force, torque) */
SD_V8 void v8_forces(const double *F, size_t i0, __m512d fr[6]) {
  __m512d t[8];
  for (int k = 0; k < 8; k++)
    t[k] = _mm512_loadu_pd(F + FK * (i0 + (size_t)k));
  transpose8(t);
  for (int c = 0; c < 6; c++)
    fr[c] = t[c];
}
/* the packed rows (t0: first line, t1: second, in lanes) and the force rows
 * (tf: force and torque) of the rows not in free flight */
SD_V8 void v8_store_rows(double *P, double *F, size_t i0, unsigned flying, __m512d t0[8],
                         __m512d t1[8], const __m512d tf6[6]) {
  const __m512d z = _mm512_setzero_pd();
  __m512d tf[8] = {tf6[0], tf6[1], tf6[2], tf6[3], tf6[4], tf6[5], z, z};
  transpose8(t0);
  transpose8(t1);
  transpose8(tf);
  for (int k = 0; k < 8; k++) {
    if (flying >> k & 1u)
      continue;
    double *pk = P + PK * (i0 + (size_t)k), *fk = F + FK * (i0 + (size_t)k);
    _mm512_store_pd(pk, t0[k]);
    _mm512_store_pd(pk + PK_VP, t1[k]);
    _mm512_mask_storeu_pd(fk, 0x3f, tf[k]);
  }
}
#undef SD_V8

#define FL_LANES 8
#define FL_BODY finish8_body
#define FL_TARGET __attribute__((target("avx512f,avx512dq")))
#define FL_V __m512d
#define FL(name) v8_##name
#define FL_CMP(x, y, pred) ((unsigned)_mm512_cmp_pd_mask(x, y, pred))
#include "finish_lanes.h"

/* finish8_body, specialised: with frozen rows among the eight, or none. */
__attribute__((target("avx512f,avx512dq"))) static void
finish8_avx512(const sd_dem_model *m, sd_dem_arrays *a, size_t i0, double *P, double *F,
               double half_prev, double h, double dt, int rot, int energies, double g_norm,
               row_inertia *memo, pass_sums *sum, chunk_sums *out) {
  int any_frozen = 0;
  if (a->frozen) {
    __m256i z8 = _mm256_loadu_si256((const __m256i *)(const void *)(a->frozen + i0));
    any_frozen = !_mm256_testz_si256(z8, z8);
  }
  if (any_frozen)
    finish8_body(m, a, i0, P, F, half_prev, h, dt, rot, energies, g_norm, memo, sum, out, 1);
  else
    finish8_body(m, a, i0, P, F, half_prev, h, dt, rot, energies, g_norm, memo, sum, out, 0);
}

/* r[0..4) := its transpose, each r[k] four doubles. */
__attribute__((target("avx2"))) static inline void transpose4(__m256d r[4]) {
  const __m256d t0 = _mm256_unpacklo_pd(r[0], r[1]), t1 = _mm256_unpackhi_pd(r[0], r[1]);
  const __m256d t2 = _mm256_unpacklo_pd(r[2], r[3]), t3 = _mm256_unpackhi_pd(r[2], r[3]);
  r[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  r[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  r[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  r[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}

/* The lanes of bits (bit k: lane k) as a vector mask: all ones or zeros. */
__attribute__((target("avx2"))) static inline __m256d lanes_of4(unsigned bits) {
  const __m256i bit = _mm256_set_epi64x(8, 4, 2, 1);
  return _mm256_castsi256_pd(
      _mm256_cmpeq_epi64(_mm256_and_si256(_mm256_set1_epi64x((long long)bits), bit), bit));
}

/* Bit k: lane k of the mask. */
__attribute__((target("avx2"))) static inline unsigned bits_of4(__m256d mask) {
  return (unsigned)_mm256_movemask_pd(mask);
}

/* Lanes that hold NaN or an infinity. */
__attribute__((target("avx2"))) static inline unsigned nonfinite4(__m256d x) {
  const __m256d abs = _mm256_andnot_pd(_mm256_set1_pd(-0.0), x);
  return bits_of4(_mm256_cmp_pd(abs, _mm256_set1_pd(INFINITY), _CMP_NLT_UQ));
}

/* The primitives of finish_lanes.h for four lanes (AVX2, CPUs without
 * AVX-512): masks are bits, made vectors of lanes where an instruction
 * takes one. */
#define SD_V4 __attribute__((target("avx2"), always_inline)) static inline
SD_V4 __m256d v4_set1(double x) { return _mm256_set1_pd(x); }
SD_V4 __m256d v4_zero(void) { return _mm256_setzero_pd(); }
SD_V4 __m256d v4_add(__m256d x, __m256d y) { return _mm256_add_pd(x, y); }
SD_V4 __m256d v4_sub(__m256d x, __m256d y) { return _mm256_sub_pd(x, y); }
SD_V4 __m256d v4_mul(__m256d x, __m256d y) { return _mm256_mul_pd(x, y); }
SD_V4 __m256d v4_div(__m256d x, __m256d y) { return _mm256_div_pd(x, y); }
SD_V4 __m256d v4_sqrt(__m256d x) { return _mm256_sqrt_pd(x); }
SD_V4 __m256d v4_flip(__m256d x) { return _mm256_xor_pd(x, _mm256_set1_pd(-0.0)); }
SD_V4 __m256d v4_loadu(const double *p) { return _mm256_loadu_pd(p); }
SD_V4 void v4_storeu(double *p, __m256d x) { _mm256_storeu_pd(p, x); }
/* y in the lanes of bits, x in the others */
SD_V4 __m256d v4_blend(unsigned bits, __m256d x, __m256d y) {
  return _mm256_blendv_pd(x, y, lanes_of4(bits));
}
SD_V4 void v4_maskstore(double *p, unsigned bits, __m256d x) {
  _mm256_maskstore_pd(p, _mm256_castpd_si256(lanes_of4(bits)), x);
}
SD_V4 unsigned v4_nonfinite(__m256d x) { return nonfinite4(x); }
/* the rows in free flight (coast != 0), marked 1, and frozen (not flying) */
SD_V4 void v4_flags(const sd_dem_arrays *a, size_t i0, int frozen_lanes, unsigned *flying,
                    unsigned *first, unsigned *still) {
  *flying = *first = *still = 0;
  for (int k = 0; k < 4; k++) {
    if (a->coast) {
      *flying |= (unsigned)(a->coast[i0 + (size_t)k] != 0) << k;
      *first |= (unsigned)(a->coast[i0 + (size_t)k] == 1) << k;
    }
    if (frozen_lanes)
      *still |= (unsigned)(a->frozen[i0 + (size_t)k] != 0) << k;
  }
  *still &= ~*flying;
}
/* fr[c]: component c of the force rows (force, torque) */
SD_V4 void v4_forces(const double *F, size_t i0, __m256d fr[6]) {
  __m256d lo[4], hi[4];
  for (int k = 0; k < 4; k++) {
    lo[k] = _mm256_loadu_pd(F + FK * (i0 + (size_t)k));
    hi[k] = _mm256_loadu_pd(F + FK * (i0 + (size_t)k) + 4);
  }
  transpose4(lo);
  transpose4(hi);
  for (int c = 0; c < 4; c++)
    fr[c] = lo[c];
  fr[4] = hi[0];
  fr[5] = hi[1];
}
/* the packed rows (t0: first line, t1: second, in lanes) and the force rows
 * (tf: force, zero torque) of the rows not in free flight */
SD_V4 void v4_store_rows(double *P, double *F, size_t i0, unsigned flying, __m256d t0[8],
                         __m256d t1[8], const __m256d tf6[6]) {
  const __m256d z = _mm256_setzero_pd();
  __m256d tf[8] = {tf6[0], tf6[1], tf6[2], tf6[3], tf6[4], tf6[5], z, z};
  transpose4(t0);
  transpose4(t0 + 4);
  transpose4(t1);
  transpose4(t1 + 4);
  transpose4(tf);
  transpose4(tf + 4);
  const __m256i two = _mm256_set_epi64x(0, 0, -1, -1); /* torque y, z of the force row */
  for (int k = 0; k < 4; k++) {
    if (flying >> k & 1u)
      continue;
    double *pk = P + PK * (i0 + (size_t)k), *fk = F + FK * (i0 + (size_t)k);
    _mm256_store_pd(pk, t0[k]);
    _mm256_store_pd(pk + 4, t0[4 + k]);
    _mm256_store_pd(pk + PK_VP, t1[k]);
    _mm256_store_pd(pk + PK_VP + 4, t1[4 + k]);
    _mm256_store_pd(fk, tf[k]);
    _mm256_maskstore_pd(fk + 4, two, tf[4 + k]);
  }
}
#undef SD_V4

#define FL_LANES 4
#define FL_BODY finish4_body
#define FL_TARGET __attribute__((target("avx2")))
#define FL_V __m256d
#define FL(name) v4_##name
#define FL_CMP(x, y, pred) bits_of4(_mm256_cmp_pd(x, y, pred))
#include "finish_lanes.h"

/* finish4_body, specialised: with frozen rows among the four, or none. */
__attribute__((target("avx2"))) static void
finish4_avx2(const sd_dem_model *m, sd_dem_arrays *a, size_t i0, double *P, double *F,
             double half_prev, double h, double dt, int rot, int energies, double g_norm,
             row_inertia *memo, pass_sums *sum, chunk_sums *out) {
  int any_frozen = 0;
  if (a->frozen)
    for (int k = 0; k < 4; k++)
      any_frozen |= a->frozen[i0 + (size_t)k] != 0;
  if (any_frozen)
    finish4_body(m, a, i0, P, F, half_prev, h, dt, rot, energies, g_norm, memo, sum, out, 1);
  else
    finish4_body(m, a, i0, P, F, half_prev, h, dt, rot, energies, g_norm, memo, sum, out, 0);
}

/* Whether rows [i, i + lanes) can take finish8_avx512 or finish4_avx2: all
 * of the memo's radius and material. */
static inline int plain_rows(const sd_dem_arrays *a, size_t i, int lanes, const row_inertia *memo) {
  int ok = 1;
  for (int k = 0; k < lanes; k++)
    ok &= (a->r[i + (size_t)k] == memo->r) & (a->mat[i + (size_t)k] == memo->mat);
  return ok;
}

/* The minimum image of eight separations along one axis: slsdem_min_image
 * in lanes (the two tests on the separation before either correction). */
__attribute__((target("avx512f,avx512dq"))) static inline __m512d
min_image8(__m512d d, double length, int periodic) {
  if (!periodic)
    return d;
  const __m512d l = _mm512_set1_pd(length);
  __mmask8 above = _mm512_cmp_pd_mask(d, _mm512_set1_pd(0.5 * length), _CMP_GT_OQ);
  __mmask8 below = _mm512_cmp_pd_mask(d, _mm512_set1_pd(-0.5 * length), _CMP_LT_OQ);
  d = _mm512_mask_sub_pd(d, above, d, l);
  return _mm512_mask_add_pd(d, below, d, l);
}

/* The scatter's primitives for eight lanes (AVX-512), with those of the
 * finishing pass (flush_lanes.h): a force row is one vector. */
#define SD_V8 __attribute__((target("avx512f,avx512dq"), always_inline)) static inline
SD_V8 void v8_kernel(contact_block *b, int clamp, int rot, int hist_on, double dt_hist) {
  contact_block_avx512(b, clamp, rot, hist_on, dt_hist);
}
/* -x (the sign bit flipped: -0.0 for 0.0, as fj -= f gives) */
/* rows[l]: component c of on[c], lane l */
SD_V8 void v8_to_rows(__m512d on[8], __m512d rows[8]) {
  transpose8(on);
  for (int l = 0; l < 8; l++)
    rows[l] = on[l];
}
SD_V8 __m512d v8_row_load(const double *p) { return _mm512_load_pd(p); }
SD_V8 void v8_row_store(double *p, __m512d r) { _mm512_store_pd(p, r); }
SD_V8 __m512d v8_row_add(__m512d x, __m512d y) { return _mm512_add_pd(x, y); }
SD_V8 __m512d v8_row_neg0(void) { return _mm512_set1_pd(-0.0); }
#undef SD_V8

#define FL_LANES 8
#define FL_FLUSH_BODY block_flush8_body
#define FL_FLUSH block_flush8
#define FL_TARGET __attribute__((target("avx512f,avx512dq")))
#define FL_V __m512d
#define FL_ROW __m512d
#define FL(name) v8_##name
#define FL_CMP(x, y, pred) ((unsigned)_mm512_cmp_pd_mask(x, y, pred))
#include "flush_lanes.h"

/* The contact law for eight lanes (contact_law.h): the pair loop's groups. */
#define CL_LAW v8_law
#define CL_TARGET __attribute__((target("avx512f,avx512dq")))
#define CL_T __m512d
#define CL_MASK unsigned
#define CL_ADD v8_add
#define CL_SUB v8_sub
#define CL_MUL v8_mul
#define CL_DIV v8_div
#define CL_SQRT v8_sqrt
#define CL_NEG v8_flip
#define CL_C v8_set1
#define CL_LT(x, y) ((unsigned)_mm512_cmp_pd_mask(x, y, _CMP_LT_OQ))
#define CL_GT(x, y) ((unsigned)_mm512_cmp_pd_mask(x, y, _CMP_GT_OQ))
#define CL_AND(p, q) ((p) & (q))
#define CL_IF(flag, p) ((flag) ? (p) : 0u)
#define CL_SEL(p, yes, no) v8_blend(p, no, yes)
#define CL_ANY(p) ((p) != 0u)
#include "contact_law.h"

/* Stores lanes `keep` of v, in lane order, at p (eight doubles written). */
__attribute__((target("avx512f,avx512dq"))) static inline void
compress_store8(double *p, __mmask8 keep, __m512d v) {
  _mm512_storeu_pd(p, _mm512_maskz_compress_pd(keep, v));
}

/* An all-zero packed row: what a skipped lane reads (no contact, no approach) */
static const _Alignas(64) double zero_row[PK];

/* The pair loop's primitives for eight lanes (AVX-512), with those of the
 * finishing pass (pairs_lanes.h). */
#define SD_V8 __attribute__((target("avx512f,avx512dq"), always_inline)) static inline
/* out[c]: component c of the eight doubles at p[l] + off, lane l */
SD_V8 void v8_rows(const double *const p[8], int off, __m512d out[8]) {
  for (int l = 0; l < 8; l++)
    out[l] = _mm512_load_pd(p[l] + off);
  transpose8(out);
}
SD_V8 __m512d v8_min_image(__m512d d, double length, int periodic) {
  return min_image8(d, length, periodic);
}
/* the lanes of keep, in lane order, at p (eight written) */
SD_V8 void v8_compress(double *p, unsigned keep, __m512d x) {
  compress_store8(p, (__mmask8)keep, x);
}
SD_V8 void v8_compress_u64(size_t *p, unsigned keep, const uint64_t *from) {
  _mm512_storeu_si512(p, _mm512_maskz_compress_epi64((__mmask8)keep, _mm512_loadu_si512(from)));
}
/* first + l for the lanes l of keep */
SD_V8 void v8_compress_seq(size_t *p, unsigned keep, size_t first) {
  const __m512i lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  _mm512_storeu_si512(
      p, _mm512_maskz_compress_epi64((__mmask8)keep,
                                     _mm512_add_epi64(_mm512_set1_epi64((long long)first), lane)));
}
/* the lanes of bits from p, zeros in the others (not read) */
SD_V8 __m512d v8_maskload(unsigned bits, const double *p) {
  return _mm512_maskz_loadu_pd((__mmask8)bits, p);
}
/* lane l: mat[idx[l]], as a double */
SD_V8 __m512d v8_mat_of(const int32_t *mat, const uint64_t *idx) {
  return _mm512_cvtepi32_pd(_mm512_i64gather_epi32(_mm512_loadu_si512((const void *)idx), mat, 4));
}
/* the rows of the lanes of live from pairs p[0..8): ii[l], jj[l] (0 past
 * live) and their packed rows pi[l], pj[l] (zero_row in the lanes of skip
 * and past live), as the per-lane loop sets them */
SD_V8 void v8_pair_rows(const slsdem_pair *p, unsigned live, unsigned skip, const double *P,
                        const double **pi, const double **pj, uint64_t *ii, uint64_t *jj) {
  _Static_assert(sizeof(slsdem_pair) == 16 && PK * sizeof(double) == 128, "row layout");
  __m512i lo, hi;
  if (live == 0xffu) {
    lo = _mm512_loadu_si512((const void *)p);
    hi = _mm512_loadu_si512((const void *)(p + 4));
  } else { /* both indices of each live pair */
    unsigned both = 0;
    for (int l = 0; l < 8; l++)
      both |= (live >> l & 1u) * 3u << 2 * l;
    lo = _mm512_maskz_loadu_epi64((__mmask8)both, (const void *)p);
    hi = _mm512_maskz_loadu_epi64((__mmask8)(both >> 8), (const void *)(p + 4));
  }
  const __m512i i = _mm512_permutex2var_epi64(lo, _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0), hi);
  const __m512i j = _mm512_permutex2var_epi64(lo, _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1), hi);
  _mm512_storeu_si512((void *)ii, i);
  _mm512_storeu_si512((void *)jj, j);
  const __m512i base = _mm512_set1_epi64((long long)(uintptr_t)P);
  const __m512i none = _mm512_set1_epi64((long long)(uintptr_t)zero_row);
  const __mmask8 off = (__mmask8)(skip | ~live);
  /* the pointers as two 256-bit halves each: with one 512-bit store per
   * side the ringing bed took 1.05 times as long (presumably v8_rows's
   * loads of one pointer wait for a 512-bit store to commit instead of
   * being forwarded from it) */
  const __m512i vi =
      _mm512_mask_blend_epi64(off, _mm512_add_epi64(base, _mm512_slli_epi64(i, 7)), none);
  const __m512i vj =
      _mm512_mask_blend_epi64(off, _mm512_add_epi64(base, _mm512_slli_epi64(j, 7)), none);
  _mm256_storeu_si256((void *)pi, _mm512_castsi512_si256(vi));
  _mm256_storeu_si256((void *)(pi + 4), _mm512_extracti64x4_epi64(vi, 1));
  _mm256_storeu_si256((void *)pj, _mm512_castsi512_si256(vj));
  _mm256_storeu_si256((void *)(pj + 4), _mm512_extracti64x4_epi64(vj, 1));
}
#undef SD_V8

#define FL_LANES 8
#define FL_PAIRS_BODY hertz_pairs8_body
#define FL_PAIRS hertz_pairs8
#define FL_TARGET __attribute__((target("avx512f,avx512dq")))
#define FL_V __m512d
#define FL_ROW __m512d
#define FL_DIRECT_MIN SD_DEM_DIRECT8
#define FL(name) v8_##name
#define FL_CMP(x, y, pred) ((unsigned)_mm512_cmp_pd_mask(x, y, pred))
#define FL_PAIRS_FLUSH block_flush8
#include "pairs_lanes.h"

/* The pair loop's primitives for four lanes (AVX2), with those of the
 * finishing pass (pairs_lanes.h). A compress is a permutation of the
 * vector's 32-bit halves from a table, the lanes past the kept ones zeroed. */
static const _Alignas(32) int32_t compress4_index[16][8] = {
    {0, 0, 0, 0, 0, 0, 0, 0}, {0, 1, 0, 0, 0, 0, 0, 0}, {2, 3, 0, 0, 0, 0, 0, 0},
    {0, 1, 2, 3, 0, 0, 0, 0}, {4, 5, 0, 0, 0, 0, 0, 0}, {0, 1, 4, 5, 0, 0, 0, 0},
    {2, 3, 4, 5, 0, 0, 0, 0}, {0, 1, 2, 3, 4, 5, 0, 0}, {6, 7, 0, 0, 0, 0, 0, 0},
    {0, 1, 6, 7, 0, 0, 0, 0}, {2, 3, 6, 7, 0, 0, 0, 0}, {0, 1, 2, 3, 6, 7, 0, 0},
    {4, 5, 6, 7, 0, 0, 0, 0}, {0, 1, 4, 5, 6, 7, 0, 0}, {2, 3, 4, 5, 6, 7, 0, 0},
    {0, 1, 2, 3, 4, 5, 6, 7}};
#define SD_V4 __attribute__((target("avx2"), always_inline)) static inline
/* out[c]: component c of the eight doubles at p[l] + off, lane l */
SD_V4 void v4_rows(const double *const p[4], int off, __m256d out[8]) {
  for (int l = 0; l < 4; l++) {
    out[l] = _mm256_load_pd(p[l] + off);
    out[4 + l] = _mm256_load_pd(p[l] + off + 4);
  }
  transpose4(out);
  transpose4(out + 4);
}
/* slsdem_min_image in lanes (the two tests on the separation before either correction) */
SD_V4 __m256d v4_min_image(__m256d d, double length, int periodic) {
  if (!periodic)
    return d;
  const __m256d l = _mm256_set1_pd(length);
  const __m256d above = _mm256_cmp_pd(d, _mm256_set1_pd(0.5 * length), _CMP_GT_OQ);
  const __m256d below = _mm256_cmp_pd(d, _mm256_set1_pd(-0.5 * length), _CMP_LT_OQ);
  d = _mm256_blendv_pd(d, _mm256_sub_pd(d, l), above);
  return _mm256_blendv_pd(d, _mm256_add_pd(d, l), below);
}
/* the kept 64-bit lanes of x in lane order, zeros after them */
SD_V4 __m256i v4_compress_bits(unsigned keep, __m256i x) {
  const __m256i idx = _mm256_load_si256((const __m256i *)(const void *)compress4_index[keep & 15u]);
  const __m256i moved = _mm256_permutevar8x32_epi32(x, idx);
  const __m256i count = _mm256_set1_epi64x(__builtin_popcount(keep & 15u));
  const __m256i lane = _mm256_set_epi64x(3, 2, 1, 0);
  return _mm256_and_si256(moved, _mm256_cmpgt_epi64(count, lane));
}
/* the lanes of keep, in lane order, at p (four written) */
SD_V4 void v4_compress(double *p, unsigned keep, __m256d x) {
  _mm256_storeu_pd(p, _mm256_castsi256_pd(v4_compress_bits(keep, _mm256_castpd_si256(x))));
}
SD_V4 void v4_compress_u64(size_t *p, unsigned keep, const uint64_t *from) {
  _mm256_storeu_si256((__m256i *)(void *)p,
                      v4_compress_bits(keep, _mm256_loadu_si256((const void *)from)));
}
/* first + l for the lanes l of keep */
SD_V4 void v4_compress_seq(size_t *p, unsigned keep, size_t first) {
  const __m256i seq =
      _mm256_add_epi64(_mm256_set1_epi64x((long long)first), _mm256_set_epi64x(3, 2, 1, 0));
  _mm256_storeu_si256((__m256i *)(void *)p, v4_compress_bits(keep, seq));
}
/* the lanes of bits from p, zeros in the others (not read) */
SD_V4 __m256d v4_maskload(unsigned bits, const double *p) {
  return _mm256_maskload_pd(p, _mm256_castpd_si256(lanes_of4(bits)));
}
/* lane l: mat[idx[l]], as a double */
SD_V4 __m256d v4_mat_of(const int32_t *mat, const uint64_t *idx) {
  return _mm256_cvtepi32_pd(
      _mm256_i64gather_epi32((const int *)mat, _mm256_loadu_si256((const void *)idx), 4));
}
/* as v8_pair_rows, for pairs p[0..4) */
SD_V4 void v4_pair_rows(const slsdem_pair *p, unsigned live, unsigned skip, const double *P,
                        const double **pi, const double **pj, uint64_t *ii, uint64_t *jj) {
  _Static_assert(sizeof(slsdem_pair) == 16 && PK * sizeof(double) == 128, "row layout");
  const __m256i lane = _mm256_set_epi64x(8, 4, 2, 1);
  const __m256i in_live =
      _mm256_cmpeq_epi64(_mm256_and_si256(_mm256_set1_epi64x(live), lane), lane);
  __m256i lo, hi;
  if (live == 0xfu) {
    lo = _mm256_loadu_si256((const void *)p);
    hi = _mm256_loadu_si256((const void *)(p + 2));
  } else { /* pair l's two indices where lane l is live */
    const __m256i m_lo = _mm256_permute4x64_epi64(in_live, 0x50); /* lanes 0 0 1 1 */
    const __m256i m_hi = _mm256_permute4x64_epi64(in_live, 0xfa); /* lanes 2 2 3 3 */
    lo = _mm256_maskload_epi64((const long long *)p, m_lo);
    hi = _mm256_maskload_epi64((const long long *)(p + 2), m_hi);
  }
  /* i0 i2 i1 i3 and j0 j2 j1 j3, in lane order */
  const __m256i i = _mm256_permute4x64_epi64(_mm256_unpacklo_epi64(lo, hi), 0xd8);
  const __m256i j = _mm256_permute4x64_epi64(_mm256_unpackhi_epi64(lo, hi), 0xd8);
  _mm256_storeu_si256((void *)ii, i);
  _mm256_storeu_si256((void *)jj, j);
  const __m256i base = _mm256_set1_epi64x((long long)(uintptr_t)P);
  const __m256i none = _mm256_set1_epi64x((long long)(uintptr_t)zero_row);
  const __m256i on = _mm256_andnot_si256(
      _mm256_cmpeq_epi64(_mm256_and_si256(_mm256_set1_epi64x(skip), lane), lane), in_live);
  _mm256_storeu_si256(
      (void *)pi, _mm256_blendv_epi8(none, _mm256_add_epi64(base, _mm256_slli_epi64(i, 7)), on));
  _mm256_storeu_si256(
      (void *)pj, _mm256_blendv_epi8(none, _mm256_add_epi64(base, _mm256_slli_epi64(j, 7)), on));
}
#undef SD_V4

/* The scatter's primitives for four lanes (AVX2): a force row is two vectors. */
#define SD_V4 __attribute__((target("avx2"), always_inline)) static inline
typedef struct row4 {
  __m256d lo, hi;
} row4;
SD_V4 void v4_kernel(contact_block *b, int clamp, int rot, int hist_on, double dt_hist) {
  contact_block_avx2(b, clamp, rot, hist_on, dt_hist);
}
/* -x (the sign bit flipped: -0.0 for 0.0, as fj -= f gives) */
/* rows[l]: component c of on[c], lane l (two vectors a row) */
SD_V4 void v4_to_rows(__m256d on[8], row4 rows[4]) {
  transpose4(on);
  transpose4(on + 4);
  for (int l = 0; l < 4; l++) {
    rows[l].lo = on[l];
    rows[l].hi = on[4 + l];
  }
}
SD_V4 row4 v4_row_load(const double *p) {
  row4 r = {_mm256_load_pd(p), _mm256_load_pd(p + 4)};
  return r;
}
SD_V4 void v4_row_store(double *p, row4 r) {
  _mm256_store_pd(p, r.lo);
  _mm256_store_pd(p + 4, r.hi);
}
SD_V4 row4 v4_row_add(row4 x, row4 y) {
  row4 r = {_mm256_add_pd(x.lo, y.lo), _mm256_add_pd(x.hi, y.hi)};
  return r;
}
SD_V4 row4 v4_row_neg0(void) {
  row4 r = {_mm256_set1_pd(-0.0), _mm256_set1_pd(-0.0)};
  return r;
}
#undef SD_V4

#define FL_LANES 4
#define FL_FLUSH_BODY block_flush4_body
#define FL_FLUSH block_flush4
#define FL_TARGET __attribute__((target("avx2")))
#define FL_V __m256d
#define FL_ROW row4
#define FL(name) v4_##name
#define FL_CMP(x, y, pred) bits_of4(_mm256_cmp_pd(x, y, pred))
#include "flush_lanes.h"

/* The contact law for four lanes (contact_law.h): the pair loop's groups. */
#define CL_LAW v4_law
#define CL_TARGET __attribute__((target("avx2")))
#define CL_T __m256d
#define CL_MASK unsigned
#define CL_ADD v4_add
#define CL_SUB v4_sub
#define CL_MUL v4_mul
#define CL_DIV v4_div
#define CL_SQRT v4_sqrt
#define CL_NEG v4_flip
#define CL_C v4_set1
#define CL_LT(x, y) bits_of4(_mm256_cmp_pd(x, y, _CMP_LT_OQ))
#define CL_GT(x, y) bits_of4(_mm256_cmp_pd(x, y, _CMP_GT_OQ))
#define CL_AND(p, q) ((p) & (q))
#define CL_IF(flag, p) ((flag) ? (p) : 0u)
#define CL_SEL(p, yes, no) v4_blend(p, no, yes)
#define CL_ANY(p) ((p) != 0u)
#include "contact_law.h"

#define FL_LANES 4
#define FL_PAIRS_BODY hertz_pairs4_body
#define FL_PAIRS hertz_pairs4
#define FL_TARGET __attribute__((target("avx2")))
#define FL_V __m256d
#define FL_ROW row4
#define FL_DIRECT_MIN SD_DEM_DIRECT4
#define FL(name) v4_##name
#define FL_CMP(x, y, pred) bits_of4(_mm256_cmp_pd(x, y, pred))
#define FL_PAIRS_FLUSH block_flush4
#include "pairs_lanes.h"
#endif

/* Pass 3 over rows [r0, r1): completes v_n from the new forces, takes the
 * energies, kicks and drifts, and prepares the next step's rows (their
 * half_prev is this step's dt / 2). Touches only these rows. */
static void finish_rows(const finish_ctx *fc, size_t r0, size_t r1, chunk_sums *out) {
  const sd_dem_model *m = fc->m;
  sd_dem_arrays *a = fc->a;
  double *P = fc->P, *F = fc->F;
  const double half_prev = fc->half_prev, h = fc->h, dt = fc->dt, g_norm = fc->g_norm;
  const int rot = fc->rot, energies = fc->energies;
  uint8_t *coast = a->coast;
  chunk_sums_init(out);
  out->pre.horizon = out->pre_fast.horizon = fc->pre_horizon;
  pass_sums *sum = &out->sum;
  row_inertia memo;
  row_inertia_init(&memo);
  /* rows before this one go one at a time: the lanes after a failed test of
   * plain_rows (a polydisperse bed would otherwise test every row) */
  size_t single_until = r0;
  const size_t lanes = (size_t)fc->lanes;
  for (size_t i = r0; i < r1; i++) {
#ifdef SD_DEM_DISPATCH
    if (lanes && i >= single_until && i + lanes <= r1) {
      if (plain_rows(a, i, (int)lanes, &memo)) {
        if (lanes == 8)
          finish8_avx512(m, a, i, P, F, half_prev, h, dt, rot, energies, g_norm, &memo, sum, out);
        else
          finish4_avx2(m, a, i, P, F, half_prev, h, dt, rot, energies, g_norm, &memo, sum, out);
        i += lanes - 1;
        continue;
      }
      single_until = i + lanes;
    }
#endif
    const row_inertia *in = inertia_of(m, &memo, a->r[i], a->mat[i]);
    if (coast && coast[i]) {
      /* free flight: the force is m g and nothing else, computed as the full
       * pass would, so the bits are the same; no packed row, no pairs */
      double ri = a->r[i], mi = in->m;
      const double pk[4] = {a->x[i], a->y[i], a->z[i], ri};
      const double fk[6] = {
          mi * m->gravity[0], mi * m->gravity[1], mi * m->gravity[2], 0.0, 0.0, 0.0};
      /* a row marked 1 gets its force and torque stored once, then is
       * marked 2: they stay m g and 0 while it flies (the marks are made
       * anew after every rebuild, and so after a restore) */
      const int store_f = coast[i] == 1;
      sums_add(sum, kick_drift(m, a, i, pk, fk, NULL, NULL, half_prev, h, dt, rot, energies, g_norm,
                               store_f, 0, in));
      if (store_f)
        coast[i] = 2;
      out->moving++;
      out->coasting++;
      if (coast_prepare(m, a, i, h, ri, in->im, &out->pre)) {
        coast[i] = 0; /* on a wall after all: the next step takes it in full */
        out->pre_breaks++;
        out->pre_wall_e += particle_prepare(m, a, i, h, rot, P, F, &out->pre, &memo);
      }
      continue;
    }
    const double *pk = P + PK * i, *fk = F + FK * i;
    if (a->frozen && a->frozen[i]) {
      store_force(a, i, fk, rot);
      a->vx[i] = a->vy[i] = a->vz[i] = 0.0;
      if (rot)
        a->wx[i] = a->wy[i] = a->wz[i] = 0.0;
      if (energies)
        sum->gpe -= in->m * (m->gravity[0] * pk[0] + m->gravity[1] * pk[1] + m->gravity[2] * pk[2]);
      out->pre_wall_e += particle_prepare(m, a, i, h, rot, P, F, &out->pre, &memo);
      continue;
    }
    out->moving++;
    const rate_ctx *mr = fc->mr;
    if (mr && (mr->prev[i] | mr->now[i])) {
      /* the pending half kick of the last step weighs its fast part by h, not
       * dt; so does the opening half kick of this one */
      double f_close[FK], f_open[FK];
      for (int c = 0; c < FK; c++)
        f_close[c] = f_open[c] = fk[c];
      if (mr->prev[i])
        for (int c = 0; c < FK; c++)
          f_close[c] = fk[c] - (1.0 - fc->rho_prev) * mr->acc_prev[FK * i + c];
      if (mr->now[i])
        for (int c = 0; c < FK; c++)
          f_open[c] = fk[c] - (1.0 - fc->rho) * mr->acc_now[FK * i + c];
      sums_add(sum, kick_drift(m, a, i, pk, fk, f_close, f_open, half_prev, h,
                               mr->now[i] ? fc->dt_fine : dt, rot, energies, g_norm, 1, 1, in));
      if (mr->now[i])
        continue; /* its fine sub-steps move it on and prepare its row */
    } else
      sums_add(sum, kick_drift(m, a, i, pk, fk, NULL, NULL, half_prev, h, dt, rot, energies, g_norm,
                               1, 1, in));
    /* the next step's rows, while this particle is in cache; overwrites pk
     * and fk, read above */
    if (mr) {
      step_stats w;
      stats_init(&w);
      out->pre_wall_e += particle_prepare(m, a, i, h, rot, P, F, &w, &memo);
      rate_prepared(mr, i, F, 0, &w, &out->pre, &out->pre_fast);
    } else
      out->pre_wall_e += particle_prepare(m, a, i, h, rot, P, F, &out->pre, &memo);
  }
}

/* The rows the finishing pass prepared for the next step, and what it found
 * of their walls (rates: by a multi-rate step, with their class accumulators). */
static void keep_prepared(sd_dem_scratch *s, const chunk_sums *all, size_t n, int rates) {
  if (all->pre_breaks) /* coasting marks cleared: the skip bits are stale */
    s->skip_pairs_version = 0;
  s->prepared = 1;
  s->prepared_rates = rates;
  s->prepared_n = n;
  s->pre = all->pre;
  s->pre_fast = all->pre_fast;
  s->pre_wall_e = all->pre_wall_e;
  s->pre_breaks = all->pre_breaks;
}

/* The report of a step from its finishing pass's sums and its stats. */
static void report_fill(sd_dem_report *rep, const pass_sums *sum, size_t moving, size_t coasting,
                        size_t breaks, double elastic, const step_stats *st) {
  rep->kinetic = sum->ke;
  rep->max_speed = sqrt(sum->vmax2);
  rep->max_drift_speed = sqrt(sum->drift2);
  rep->elastic = elastic;
  rep->gravity_pe = sum->gpe;
  rep->n_moving = moving;
  rep->n_coasting = coasting;
  rep->coast_breaks = breaks;
  rep->force_ratio = moving ? sum->fratio / (double)moving : 0.0;
  rep->nonfinite = sum->bad || !isfinite(sum->ke);
  rep->max_overlap_rel = st->max_ov;
  rep->contact_speed = sqrt(st->v_eq2);
  rep->approach_speed = st->approach_v;
  rep->approach_time = st->approach_t;
  rep->contacts = st->contacts;
}

/* Which pairs of one thread's list a step skips (pair_sink.skip_bits): the
 * bits of the last call when the list and the marks are the same, else made
 * anew, with the test of hertz_pairs. NULL when either version is unknown,
 * or when this step took a coasting row out of free flight (breaks: its
 * marks changed since they were versioned). Why: in a bed that rings down,
 * the four flags per pair and their tests held a tenth of the pair loop,
 * for marks that change only at rebuilds and freezes. */
static const uint8_t *pair_skip_bits(sd_dem_scratch *s, const sd_dem_arrays *a, size_t breaks) {
  const size_t n = a->n, np = a->n_pairs;
  if (breaks || a->pairs_version == 0 || a->marks_version == 0) {
    s->skip_pairs_version = 0;
    return NULL;
  }
  if (s->skip_pairs_version == a->pairs_version && s->skip_marks_version == a->marks_version &&
      s->skip_n == n && s->skip_np == np)
    return s->skip_bits;
  const size_t bytes = np / 8 + 2; /* a loop reads two bytes from q / 8 */
  if (s->cap_skip < bytes) {
    uint8_t *b = realloc(s->skip_bits, bytes);
    if (!b) {
      s->skip_pairs_version = 0;
      return NULL; /* the marks are read pair by pair */
    }
    s->skip_bits = b;
    s->cap_skip = bytes;
  }
  uint8_t *bits = s->skip_bits;
  memset(bits, 0, bytes);
  const uint8_t *coast = a->coast;
  const int32_t *frozen = a->frozen;
  for (size_t q = 0; q < np; q++) {
    size_t i = (size_t)a->pairs[q].i, j = (size_t)a->pairs[q].j;
    bits[q >> 3] |= (uint8_t)(pair_skipped(coast, frozen, i, j) << (q & 7u));
  }
  s->skip_pairs_version = a->pairs_version;
  s->skip_marks_version = a->marks_version;
  s->skip_n = n;
  s->skip_np = np;
  return bits;
}

/* The same for the threads' owner lists (sd_dem_owned.entry_skip, in entry
 * order), with each owner block's count of its entries (1 for a pair whose
 * rows are read, a quarter for a skip: tally_add's, summed exactly in any
 * order) into o->block_count. NULL as pair_skip_bits, or out of memory.
 * Why: the owner lists' loop tested the flags and counted its blocks pair
 * by pair at every step. */
static const uint8_t *entry_skip_bits(sd_dem_owned *o, const sd_dem_arrays *a, size_t breaks) {
  const size_t ne = o->start[o->threads];
  const size_t n_blocks = (o->n + ((size_t)1 << OWNER_SHIFT) - 1) >> OWNER_SHIFT;
  if (breaks || a->marks_version == 0 || o->made == 0 || o->version == 0) {
    o->skip_made = 0;
    return NULL;
  }
  if (o->skip_made == o->made && o->skip_marks == a->marks_version)
    return o->entry_skip;
  o->skip_made = 0;
  const size_t bytes = ne / 8 + 2; /* a loop reads two bytes from e / 8 */
  if ((o->cap_entry_skip < bytes && room((void **)&o->entry_skip, bytes, 1)) ||
      (o->cap_block_count < n_blocks && room((void **)&o->block_count, n_blocks, sizeof(double))))
    return NULL; /* the marks are read and the blocks counted pair by pair */
  if (o->cap_entry_skip < bytes)
    o->cap_entry_skip = bytes;
  if (o->cap_block_count < n_blocks)
    o->cap_block_count = n_blocks;
  uint8_t *bits = o->entry_skip;
  memset(bits, 0, bytes);
  for (size_t c = 0; c < n_blocks; c++)
    o->block_count[c] = 0.0;
  for (size_t e = 0; e < ne; e++) {
    const size_t i = (size_t)o->entry_pairs[e].i, j = (size_t)o->entry_pairs[e].j;
    const unsigned side = (unsigned)(o->entries[e] & 3u);
    const unsigned sk = pair_skipped(a->coast, a->frozen, i, j);
    bits[e >> 3] |= (uint8_t)(sk << (e & 7u));
    o->block_count[((side & 1u) ? i : j) >> OWNER_SHIFT] += sk ? 0.25 : 1.0;
  }
  o->skip_made = o->made;
  o->skip_marks = a->marks_version;
  return bits;
}

int sd_dem_step(const sd_dem_model *m, sd_dem_arrays *a, sd_dem_scratch *s, double dt, int energies,
                sd_dem_report *rep) {
  size_t n = a->n, np = a->n_pairs;
  const int rot = m->rotation;
  const int approach = 1;
  const int nthreads = m->threads > 0 ? m->threads : 1;
  const int par_particles = nthreads > 1 && n > 8192 && !energies;
  const int par_pairs = nthreads > 1 && np > 8192;
  const int blocked = m->law == SD_DEM_HERTZ && !m->rolling;
  /* threads with their own rows and pairs for the life of the pair list
   * (sd_dem_owned): no slots, nothing summed after the pairs */
  const int owner_mode = blocked && par_pairs && par_particles && a->pairs_version != 0;
  int rc;
  if ((rc = grow(&s->vp, &s->cap_particles, n, PK)) != 0 ||
      (rc = grow(&s->fk, &s->cap_fk, n, FK)) != 0)
    return rc;
  if (par_pairs && !owner_mode && (rc = grow(&s->pf, &s->cap_pairs, np, 9)) != 0)
    return rc;
  if (energies && par_pairs && (rc = grow(&s->pe, &s->cap_pe, np, 1)) != 0)
    return rc;
  memset(rep, 0, sizeof *rep);
  const double half_prev = s->primed ? 0.5 * s->dt_prev : 0.0;
  const double dt_hist = s->primed ? s->dt_prev : 0.0;
  double *P = s->vp, *F = s->fk;
  size_t breaks = 0; /* coasting rows found on a wall */
  step_stats st;
  stats_init(&st);
  const double horizon = pair_horizon(m, dt);
  st.horizon = horizon;

  /* 1. packed rows, predicted velocities, gravity and walls (per particle),
   * unless the last step prepared them */
  double wall_e = 0.0;
  const int reuse = a->continues && s->prepared && s->prepared_n == n;
  /* the ghosts the last step packed, if it was this kind of step */
  const uint64_t ghosts_for = s->owned.ghost_made;
  s->owned.ghost_made = 0;
  if (reuse) {
    st = s->pre; /* its walls were noted with the next_horizon of the last step */
    st.horizon = horizon;
    wall_e = s->pre_wall_e;
    breaks = s->pre_breaks;
  } else if (par_particles) {
#pragma omp parallel num_threads(nthreads)
    {
      step_stats local;
      stats_init(&local);
      local.horizon = horizon;
      row_inertia memo;
      row_inertia_init(&memo);
#pragma omp for schedule(static) reduction(+ : breaks)
      for (size_t i = 0; i < n; i++)
        (void)prepare_row(m, a, i, half_prev, rot, P, F, &local, &breaks, &memo);
#pragma omp critical
      stats_merge(&st, &local);
    }
  } else {
    row_inertia memo;
    row_inertia_init(&memo);
    for (size_t i = 0; i < n; i++)
      wall_e += prepare_row(m, a, i, half_prev, rot, P, F, &st, &breaks, &memo);
  }
  s->prepared = 0;
  if (breaks) /* coasting marks cleared: the skip bits are stale */
    s->skip_pairs_version = 0;

  /* the threads' shares: contiguous ranges of row chunks and of pair chunks
   * with equal work, as the last step measured it */
  const size_t n_chunks = (n + ROW_CHUNK - 1) / ROW_CHUNK;
  const size_t n_pchunks = (np + PAIR_CHUNK - 1) / PAIR_CHUNK;
  size_t *row_bounds = NULL, *pair_bounds = NULL;
  if (par_pairs || par_particles) {
    if (s->cap_bounds < 2 * ((size_t)nthreads + 1)) {
      size_t *b = realloc(s->bounds, 2 * ((size_t)nthreads + 1) * sizeof *b);
      if (!b)
        return SLSDEM_ERR_NOMEM;
      s->bounds = b;
      s->cap_bounds = 2 * ((size_t)nthreads + 1);
    }
    row_bounds = s->bounds;
    pair_bounds = s->bounds + nthreads + 1;
    if ((rc = work_table(&s->row_work, &s->cap_row_work, &s->row_work_for, n_chunks, n)) != 0 ||
        (rc = work_table(&s->pair_work, &s->cap_pair_work, &s->pair_work_for, n_pchunks, np)) != 0)
      return rc;
    if (owner_mode) {
      if ((rc = owned_lists(s, a, (size_t)nthreads, m->ghosts)) != 0)
        return rc;
      /* the pass after the pairs has its own shares: its work and the pairs'
       * lie in different rows, and a barrier separates the two */
      split_work(s->row_work, n_chunks, (size_t)nthreads, row_bounds);
    } else {
      split_work(s->row_work, n_chunks, (size_t)nthreads, row_bounds);
      split_work(s->pair_work, n_pchunks, (size_t)nthreads, pair_bounds);
    }
  }

  /* 2. pair forces, summed in list order after the walls (deterministic and
   * independent of the thread count: threads either add only into their own
   * rows, visiting their pairs in list order (owner mode, with pass 3), or
   * fill per-pair slots and sum them in the same order) */
  double pair_e = 0.0;
  /* the instruction set chosen once: it selects the contact kernel and
   * whether the finishing pass goes eight rows at a time */
  const contact_block_fn kernel = contact_block_select(m);
  const contact_block_fn block_fn = blocked ? kernel : NULL;
  if (owner_mode) {
    /* with pass 3, below */
  } else if (par_pairs) {
    double *pf = s->pf, *pe = energies ? s->pe : NULL;
#pragma omp parallel num_threads(nthreads)
    {
      step_stats local;
      stats_init(&local);
      local.horizon = horizon;
      if (blocked) {
        contact_block b;
        pair_sink sink = {NULL, pf, pe, 0.0, NULL, NULL, 0, NULL, NULL, NULL, energies, NULL};
        /* each pair has its own slot: who computes it does not change the bits */
        for (size_t t = thread_id(); t < (size_t)nthreads; t += team_size())
          for (size_t c = pair_bounds[t]; c < pair_bounds[t + 1]; c++) {
            size_t q0 = c * PAIR_CHUNK, q1 = q0 + PAIR_CHUNK < np ? q0 + PAIR_CHUNK : np;
            size_t read = hertz_pairs(m, a, P, NULL, q0, q1, dt_hist, rot, block_fn, &b, &sink,
                                      &local, NULL, NULL);
            s->pair_work[c] = (double)read + 0.25 * (double)(q1 - q0); /* a skip is not free */
          }
      } else {
        pair_memo memo;
        memo_init(&memo);
#pragma omp for schedule(static)
        for (size_t q = 0; q < np; q++) {
          double e = 0.0;
          size_t i = (size_t)a->pairs[q].i, j = (size_t)a->pairs[q].j;
          double *out = pf + 9 * q;
          if ((a->coast && (a->coast[i] | a->coast[j])) ||
              !pair_kernel(m, a, P, i, j, a->hx, a->hy, a->hz, q, dt_hist, rot, approach, &memo,
                           &local, out, &e))
            for (int c = 0; c < 9; c++)
              out[c] = 0.0;
          if (pe)
            pe[q] = e;
        }
      }
#pragma omp critical
      stats_merge(&st, &local);
    }
    /* each thread sums into its own rows, visiting the pairs in list order:
     * every row gets its terms in the order of the one-thread loop */
#pragma omp parallel num_threads(nthreads)
    {
      for (size_t t = thread_id(); t < (size_t)nthreads; t += team_size()) {
        size_t r0 = row_bounds[t] * ROW_CHUNK, r1 = row_bounds[t + 1] * ROW_CHUNK;
        add_pairs_to_rows(F, a->pairs, pf, np, r0 < n ? r0 : n, r1 < n ? r1 : n, rot);
      }
    }
    if (pe)
      for (size_t q = 0; q < np; q++)
        pair_e += pe[q];
  } else if (blocked) {
    contact_block b;
    memset(&b, 0, sizeof b); /* hertz_pairs8, hertz_pairs4 */
    pair_sink sink = {F, NULL, NULL, 0.0, NULL, NULL, 0, NULL, NULL, NULL, energies, NULL};
#ifdef SD_DEM_DISPATCH
    if ((kernel == contact_block_avx512 || kernel == contact_block_avx2) && (a->coast || a->frozen))
      sink.skip_bits = pair_skip_bits(s, a, breaks);
    if (kernel == contact_block_avx512)
      (void)hertz_pairs8(m, a, P, NULL, 0, np, dt_hist, rot, &b, &sink, &st, NULL);
    else if (kernel == contact_block_avx2)
      (void)hertz_pairs4(m, a, P, NULL, 0, np, dt_hist, rot, &b, &sink, &st, NULL);
    else
#endif
      hertz_pairs(m, a, P, NULL, 0, np, dt_hist, rot, block_fn, &b, &sink, &st, NULL, NULL);
    pair_e = sink.energy;
  } else {
    pair_memo memo;
    memo_init(&memo);
    double out[9];
    for (size_t q = 0; q < np; q++) {
      double e = 0.0;
      size_t i = (size_t)a->pairs[q].i, j = (size_t)a->pairs[q].j;
      if (a->coast && (a->coast[i] | a->coast[j]))
        continue;
      if (pair_kernel(m, a, P, i, j, a->hx, a->hy, a->hz, q, dt_hist, rot, approach, &memo, &st,
                      out, &e)) {
        add_pair(F, i, j, out, rot);
        pair_e += e;
      }
    }
  }

  /* 3. finish v_n, take energies, then kick and drift, and prepare the next
   * step's rows while each particle is in cache; in chunks of rows whose sums
   * are added in chunk order, so the report does not depend on the thread
   * count (each row's own arithmetic never did) */
  const double g_norm = sqrt(m->gravity[0] * m->gravity[0] + m->gravity[1] * m->gravity[1] +
                             m->gravity[2] * m->gravity[2]);
  if (s->cap_chunks < n_chunks) {
    chunk_sums *c = realloc(s->chunks, n_chunks * sizeof *c);
    if (!c)
      return SLSDEM_ERR_NOMEM;
    s->chunks = c;
    s->cap_chunks = n_chunks;
  }
  chunk_sums *chunks = s->chunks;
  int lanes = 0;
#ifdef SD_DEM_DISPATCH
  if (!m->blade)
    lanes = kernel == contact_block_avx512 ? 8 : kernel == contact_block_avx2 ? 4 : 0;
#endif
  const finish_ctx fc = {
      m,    a,   P,   F,  half_prev,           0.5 * dt, dt, rot, energies, g_norm,
      NULL, 1.0, 1.0, dt, next_horizon(m, dt), lanes};
  if (owner_mode) {
    sd_dem_owned *o = &s->owned;
    const int hist_on = a->hx != NULL;
    /* ghosts packed by the last step for these very lists, over rows it
     * left as they are */
    const int ghosts_fresh = m->ghosts && reuse && ghosts_for != 0 && ghosts_for == o->made;
    /* the vector loops' skips as bits and the blocks' counts made once per
     * lists and marks (not with ghosts: their lanes are set up pair by pair) */
    const uint8_t *entry_skip = NULL;
#ifdef SD_DEM_DISPATCH
    if ((kernel == contact_block_avx512 || kernel == contact_block_avx2) && !ghosts_fresh)
      entry_skip = entry_skip_bits(o, a, breaks);
#endif
#pragma omp parallel num_threads(nthreads)
    {
      step_stats local;
      stats_init(&local);
      local.horizon = horizon;
      contact_block b;
      memset(&b, 0, sizeof b); /* hertz_pairs8, hertz_pairs4 */
      for (size_t t = thread_id(); t < (size_t)nthreads; t += team_size()) {
        double t0 = wall_seconds();
        pair_sink sink = {F,
                          NULL,
                          NULL,
                          0.0,
                          o->defer_q + o->defer_start[t],
                          o->defer_h + 3 * o->defer_start[t],
                          0,
                          ghosts_fresh ? o->ghost : NULL,
                          o->entry_slot,
                          o->entry_pairs,
                          energies,
                          entry_skip};
        double *step_cost = o->block_step_cost;
        for (size_t c = o->bounds[t]; c < o->bounds[t + 1]; c++)
          step_cost[c] = entry_skip ? o->block_count[c] : 0.0;
#ifdef SD_DEM_DISPATCH
        if (kernel == contact_block_avx512)
          (void)hertz_pairs8(m, a, P, o->entries, o->start[t], o->start[t + 1], dt_hist, rot, &b,
                             &sink, &local, entry_skip ? NULL : step_cost);
        else if (kernel == contact_block_avx2)
          (void)hertz_pairs4(m, a, P, o->entries, o->start[t], o->start[t + 1], dt_hist, rot, &b,
                             &sink, &local, entry_skip ? NULL : step_cost);
        else
#endif
          (void)hertz_pairs(m, a, P, o->entries, o->start[t], o->start[t + 1], dt_hist, rot,
                            block_fn, &b, &sink, &local, step_cost, NULL);
        o->defer_n[t] = sink.n_defer;
        o->pair_seconds[t] = wall_seconds() - t0;
        /* the range's pair time shared out over its blocks by their counts,
         * summed since the last split: the next split's costs */
        double count = 0.0;
        for (size_t c = o->bounds[t]; c < o->bounds[t + 1]; c++)
          count += step_cost[c];
        double per = count > 0.0 ? o->pair_seconds[t] / count : 0.0;
        for (size_t c = o->bounds[t]; c < o->bounds[t + 1]; c++)
          o->block_pair_cost[c] += per * step_cost[c];
      }
#pragma omp critical
      stats_merge(&st, &local);
      /* every pair has been read: the shared springs can be written, and the
       * rows the other thread reads can be prepared anew */
#pragma omp barrier
#pragma omp master
      {
        /* the wait at that barrier, for the balance metric */
        add_balance(o->pair_seconds, (size_t)nthreads, &o->pair_seconds_slowest,
                    &o->pair_seconds_mean);
        o->split_steps++;
      }
      for (size_t t = thread_id(); t < (size_t)nthreads; t += team_size()) {
        if (hist_on)
          for (size_t k = 0; k < o->defer_n[t]; k++) {
            size_t q = o->defer_q[o->defer_start[t] + k];
            const double *h = o->defer_h + 3 * (o->defer_start[t] + k);
            a->hx[q] = h[0];
            a->hy[q] = h[1];
            a->hz[q] = h[2];
          }
        double share = 0.0;
        for (size_t c = row_bounds[t]; c < row_bounds[t + 1]; c++) {
          size_t r1 = chunk_end(c, n);
          double t0 = wall_seconds();
          finish_rows(&fc, c * ROW_CHUNK, r1, &chunks[c]);
          s->row_work[c] = wall_seconds() - t0; /* the next step's shares */
          share += s->row_work[c];
        }
        /* the rows just finished are in this core's cache: their ghosts for
         * the next step's pairs */
        if (m->ghosts && row_bounds[t] < row_bounds[t + 1])
          pack_ghosts(o, a, P, row_bounds[t] * ROW_CHUNK, chunk_end(row_bounds[t + 1] - 1, n), rot);
        o->finish_seconds[t] = share;
      }
    }
    o->ghost_made = m->ghosts ? o->made : 0;
    o->ghost_steps += (uint64_t)ghosts_fresh;
    /* the wait at the region's end, for the balance metric */
    add_balance(o->finish_seconds, (size_t)nthreads, &o->finish_seconds_slowest,
                &o->finish_seconds_mean);
  } else if (par_particles) {
#pragma omp parallel num_threads(nthreads)
    {
      for (size_t t = thread_id(); t < (size_t)nthreads; t += team_size())
        for (size_t c = row_bounds[t]; c < row_bounds[t + 1]; c++) {
          size_t r1 = chunk_end(c, n);
          finish_rows(&fc, c * ROW_CHUNK, r1, &chunks[c]);
          /* the next step's shares: a row in contact costs about three coasting
           * or frozen ones */
          const chunk_sums *k = &chunks[c];
          s->row_work[c] = 3.0 * (double)(k->moving - k->coasting) + (double)k->coasting +
                           (double)(r1 - c * ROW_CHUNK - k->moving);
        }
    }
  } else
    for (size_t c = 0; c < n_chunks; c++) {
      size_t r1 = chunk_end(c, n);
      finish_rows(&fc, c * ROW_CHUNK, r1, &chunks[c]);
    }
  chunk_sums all;
  chunk_sums_init(&all);
  for (size_t c = 0; c < n_chunks; c++)
    chunk_sums_add(&all, &chunks[c]);
  const pass_sums sum = all.sum;
  const size_t moving = all.moving, coasting = all.coasting;
  keep_prepared(s, &all, n, 0);
  report_fill(rep, &sum, moving, coasting, breaks, energies ? pair_e + wall_e : 0.0, &st);
  memcpy(s->closing_t, st.closing_t, sizeof s->closing_t);
  s->primed = 1;
  s->dt_prev = dt;
  return 0;
}

void sd_dem_rate_thresholds(const sd_dem_model *m, const double *rmin, double fraction_collision,
                            double fraction_rayleigh, double dt, sd_dem_rates *r) {
  /* a contact's need by the adaptive rule is fraction_collision t_c(v_eq); a
   * contact at rest under load oscillates with a half-period 0.7794 t_c(v_eq)
   * (pi / w at the overlap an impact at v_eq reaches: 2.508 against 3.218
   * (m* / k)^(2/5) v^(-1/5)), and the coarse step must resolve that one too:
   * with 1.25 dt alone a frictional pour of the packing test crept and never
   * settled (validation_dynamics_multirate) */
  const double fc = fraction_collision, fr = fraction_rayleigh, need = 1.25 * dt / 0.7794;
  double lo = 1e-12, hi = 1e6; /* m/s */
  if (sd_dem_stable_dt_for(m, rmin, lo, fc, fr) < need)
    hi = lo; /* every contact needs the fine step */
  else if (sd_dem_stable_dt_for(m, rmin, hi, fc, fr) >= need)
    lo = hi;
  else
    for (int it = 0; it < 100 && hi > lo * (1.0 + 1e-6); it++) {
      double mid = sqrt(lo * hi);
      if (sd_dem_stable_dt_for(m, rmin, mid, fc, fr) >= need)
        lo = mid;
      else
        hi = mid;
    }
  r->v_threshold = lo;
  r->gap_time = 2.0 * need + dt;
}

static int room_bytes(uint8_t **p, size_t n) {
  void *q = realloc(*p, n ? n : 1);
  if (!q)
    return SLSDEM_ERR_NOMEM;
  *p = q;
  return 0;
}

/* A fine row's drift velocity and spin, share of them, added into its mean
 * motion over the step (first: set it instead). */
static inline void mean_motion_add(double *const *mm, const sd_dem_arrays *a, size_t i, int rot,
                                   double share, int first) {
  double u[6];
  half_step_motion(a, i, rot, u);
  for (int c = 0; c < 6; c++)
    mm[c][i] = (first ? 0.0 : mm[c][i]) + share * u[c];
}

/* One fine sub-step's kick and drift of row i under its fast force fk (the
 * closing half of one sub-step and the opening half of the next). */
static inline void fine_kick_drift(const sd_dem_model *m, sd_dem_arrays *a, size_t i,
                                   const double *fk, double h, int rot, pass_sums *sum,
                                   row_inertia *memo) {
  const row_inertia *in = inertia_of(m, memo, a->r[i], a->mat[i]);
  double im = in->im;
  double vx = a->vx[i] + h * fk[0] * im;
  double vy = a->vy[i] + h * fk[1] * im;
  double vz = a->vz[i] + h * fk[2] * im;
  a->vx[i] = vx;
  a->vy[i] = vy;
  a->vz[i] = vz;
  double d2 = vx * vx + vy * vy + vz * vz;
  if (d2 > sum->drift2)
    sum->drift2 = d2;
  double p[3] = {a->x[i] + h * vx, a->y[i] + h * vy, a->z[i] + h * vz};
  for (int ax = 0; ax < 3; ax++)
    if (m->periodic[ax] && (p[ax] < m->lo[ax] || p[ax] >= m->hi[ax])) {
      p[ax] -= m->length[ax] * floor((p[ax] - m->lo[ax]) / m->length[ax]);
      if (p[ax] >= m->hi[ax])
        p[ax] = m->lo[ax];
    }
  a->x[i] = p[0];
  a->y[i] = p[1];
  a->z[i] = p[2];
  if (rot) {
    double ii = in->ii;
    a->wx[i] += h * fk[3] * ii;
    a->wy[i] += h * fk[4] * ii;
    a->wz[i] += h * fk[5] * ii;
  }
  if (!isfinite(d2) || !isfinite(fk[0] + fk[1] + fk[2]))
    sum->bad = 1;
}

int sd_dem_step_rates(const sd_dem_model *m, sd_dem_arrays *a, sd_dem_scratch *s, double dt,
                      sd_dem_rates *r, int energies, sd_dem_report *rep) {
  const size_t n = a->n, np = a->n_pairs;
  const int rot = m->rotation;
  if (m->threads > 1 || m->law != SD_DEM_HERTZ || m->rolling || r->substeps < 2)
    return SLSDEM_ERR_INVALID;
  const int R = r->substeps;
  s->owned.ghost_made = 0; /* this step moves rows without packing their ghosts */
  const double h = dt / (double)R;
  int rc;
  if ((rc = grow(&s->vp, &s->cap_particles, n, PK)) != 0 ||
      (rc = grow(&s->fk, &s->cap_fk, n, FK)) != 0 ||
      (rc = grow(&s->acc_prev, &s->cap_acc_prev, n, FK)) != 0 ||
      (rc = grow(&s->acc_now, &s->cap_acc_now, n, FK)) != 0)
    return rc;
  if (s->cap_rate_rows < n) {
    if ((rc = room_bytes(&s->rate_prev, n)) != 0 || (rc = room_bytes(&s->rate_now, n)) != 0 ||
        (rc = room_bytes(&s->rate_mark, n)) != 0 ||
        (rc = room((void **)&s->fine_rows, n, sizeof *s->fine_rows)) != 0)
      return rc;
    s->cap_rate_rows = n;
  }
  if (s->cap_fast_pairs < np) {
    if ((rc = room((void **)&s->fast_pairs, np, sizeof *s->fast_pairs)) != 0)
      return rc;
    s->cap_fast_pairs = np;
  }
  memset(rep, 0, sizeof *rep);
  uint8_t *prev = s->rate_prev, *now = s->rate_now, *mark = s->rate_mark;
  size_t *fine = s->fine_rows, n_fine = 0;
  /* this step's classes; frozen and coasting rows are coarse, and a coasting
   * row that was fine (its gravity then weighed by h) takes the full pass */
  for (size_t i = 0; i < n; i++) {
    int32_t c = r->classes[i];
    int frozen = a->frozen && a->frozen[i];
    prev[i] = (uint8_t)(c & 1);
    if (prev[i] && a->coast && a->coast[i])
      a->coast[i] = 0;
    now[i] = (uint8_t)((c >> 1) & 1 && !frozen && !(a->coast && a->coast[i]));
    mark[i] = 0;
    if (now[i])
      fine[n_fine++] = i;
  }
  const double half_prev = s->primed ? 0.5 * s->dt_prev : 0.0;
  const double dt_hist = s->primed ? s->dt_prev : 0.0;
  const double rho_prev =
      s->primed && s->dt_fine_prev > 0.0 && s->dt_prev > 0.0 ? s->dt_fine_prev / s->dt_prev : 1.0;
  double *P = s->vp, *F = s->fk;
  step_stats st, fast;
  stats_init(&st);
  stats_init(&fast);
  rate_ctx mr = {prev,
                 now,
                 mark,
                 s->acc_prev,
                 s->acc_now,
                 r->v_threshold,
                 r->v_threshold * r->v_threshold,
                 r->gap_time,
                 rho_prev,
                 r->mean_motion,
                 &fast,
                 s->fast_pairs,
                 0,
                 0};
  size_t breaks = 0;

  /* 1. rows at x_n, unless the last step prepared them */
  double wall_e = 0.0;
  const int reuse = a->continues && s->prepared && s->prepared_rates && s->prepared_n == n;
  if (reuse) {
    st = s->pre;
    fast = s->pre_fast;
    wall_e = s->pre_wall_e;
    breaks = s->pre_breaks;
  } else {
    row_inertia memo;
    row_inertia_init(&memo);
    for (size_t i = 0; i < n; i++) {
      step_stats w;
      stats_init(&w);
      wall_e += prepare_row(m, a, i, half_prev, rot, P, F, &w, &breaks, &memo);
      stats_merge(now[i] ? &fast : &st, &w);
      if (a->coast && a->coast[i])
        continue;
      for (int c = 0; c < FK; c++) {
        if (prev[i])
          s->acc_prev[FK * i + c] = F[FK * i + c];
        if (now[i])
          s->acc_now[FK * i + c] = F[FK * i + c];
      }
    }
  }
  s->prepared = 0;
  if (breaks) /* coasting marks cleared: the skip bits are stale */
    s->skip_pairs_version = 0;

  /* 2. every listed pair at x_n, into the total force and, by class, into the
   * rate accumulators; the fast ones listed for the sub-steps */
  const contact_block_fn block_fn = contact_block_select(m);
  contact_block b;
  pair_sink sink = {F, NULL, NULL, 0.0, NULL, NULL, 0, NULL, NULL, NULL, energies, NULL};
  hertz_pairs(m, a, P, NULL, 0, np, dt_hist, rot, block_fn, &b, &sink, &st, NULL, &mr);
  const double pair_e = sink.energy;

  /* 3. complete v_n, kick, drift the coarse rows by dt and the fine ones by
   * their first sub-step, prepare the coarse rows' next step */
  const double g_norm = sqrt(m->gravity[0] * m->gravity[0] + m->gravity[1] * m->gravity[1] +
                             m->gravity[2] * m->gravity[2]);
  const finish_ctx fc = {m,        a,      P,   F,        half_prev, 0.5 * dt, dt,       rot,
                         energies, g_norm, &mr, rho_prev, 1.0 / R,   h,        INFINITY, 0};
  chunk_sums all;
  finish_rows(&fc, 0, n, &all);
  pass_sums sum = all.sum;

  /* 4. the fine rows' remaining sub-steps under their fast force: gravity,
   * walls and the fast pairs; the fast force at x_n is their C part */
  const size_t nq = mr.n_fast;
  const uint64_t *fq = mr.fast_pairs;
  rate_ctx inner = mr;
  inner.marks_only = 1;
  const double share = 1.0 / R;
  for (size_t k = 0; k < n_fine; k++) {
    size_t i = fine[k];
    for (int c = 0; c < FK; c++)
      F[FK * i + c] = s->acc_now[FK * i + c];
    mean_motion_add(r->mean_motion, a, i, rot, share, 1);
  }
  row_inertia memo;
  row_inertia_init(&memo);
  for (int sub = 1; sub < R; sub++) {
    for (size_t k = 0; k < n_fine; k++) {
      size_t i = fine[k];
      double *pk = P + PK * i, *fk = F + FK * i;
      const row_inertia *in = inertia_of(m, &memo, a->r[i], a->mat[i]);
      double im = in->im;
      double *v = pk + PK_VP;
      v[0] = a->vx[i] + 0.5 * h * fk[0] * im;
      v[1] = a->vy[i] + 0.5 * h * fk[1] * im;
      v[2] = a->vz[i] + 0.5 * h * fk[2] * im;
      if (rot) {
        double ii = in->ii;
        v[3] = a->wx[i] + 0.5 * h * fk[3] * ii;
        v[4] = a->wy[i] + 0.5 * h * fk[4] * ii;
        v[5] = a->wz[i] + 0.5 * h * fk[5] * ii;
      } else
        v[3] = v[4] = v[5] = 0.0;
      step_stats w;
      stats_init(&w);
      (void)row_prepare(m, a, i, P, F, &w, in->m);
      rate_wall_mark(&mr, i, &w);
      w.contacts = 0; /* counted once per step, at its start */
      stats_merge(&fast, &w);
    }
    /* the fast pairs in blocks, as the step's pair loop, marking only */
    long long counted = fast.contacts; /* a contact counts once per step, at its start */
    pair_sink fsink = {F, NULL, NULL, 0.0, NULL, NULL, 0, NULL, NULL, NULL, energies, NULL};
    (void)hertz_pairs(m, a, P, fq, 0, nq, h, rot, block_fn, &b, &fsink, &fast, NULL, &inner);
    fast.contacts = counted;
    for (size_t k = 0; k < n_fine; k++) {
      fine_kick_drift(m, a, fine[k], F + FK * fine[k], h, rot, &sum, &memo);
      mean_motion_add(r->mean_motion, a, fine[k], rot, share, 0);
    }
  }
  /* their rows at x_{n+1}: the predictor completes the fast half kick with
   * the last fast force and the slow one with the slow force at x_n */
  for (size_t k = 0; k < n_fine; k++) {
    size_t i = fine[k];
    double *pk = P + PK * i, *fk = F + FK * i;
    const double *C = s->acc_now + FK * i;
    const row_inertia *in = inertia_of(m, &memo, a->r[i], a->mat[i]);
    double im = in->im;
    const double tot[6] = {a->fx[i],
                           a->fy[i],
                           a->fz[i],
                           rot ? a->tx[i] : 0.0,
                           rot ? a->ty[i] : 0.0,
                           rot ? a->tz[i] : 0.0};
    double *v = pk + PK_VP;
    v[0] = a->vx[i] + (0.5 * h * fk[0] + 0.5 * dt * (tot[0] - C[0])) * im;
    v[1] = a->vy[i] + (0.5 * h * fk[1] + 0.5 * dt * (tot[1] - C[1])) * im;
    v[2] = a->vz[i] + (0.5 * h * fk[2] + 0.5 * dt * (tot[2] - C[2])) * im;
    if (rot) {
      double ii = in->ii;
      v[3] = a->wx[i] + (0.5 * h * fk[3] + 0.5 * dt * (tot[3] - C[3])) * ii;
      v[4] = a->wy[i] + (0.5 * h * fk[4] + 0.5 * dt * (tot[4] - C[4])) * ii;
      v[5] = a->wz[i] + (0.5 * h * fk[5] + 0.5 * dt * (tot[5] - C[5])) * ii;
    } else
      v[3] = v[4] = v[5] = 0.0;
    step_stats w;
    stats_init(&w);
    all.pre_wall_e += row_prepare(m, a, i, P, F, &w, in->m);
    rate_prepared(&mr, i, F, 1, &w, &all.pre, &all.pre_fast);
  }

  /* the next step's classes */
  for (size_t i = 0; i < n; i++) {
    int frozen = a->frozen && a->frozen[i];
    r->classes[i] = (int32_t)(now[i] | (mark[i] && !frozen) << 1);
  }
  keep_prepared(s, &all, n, 1);
  step_stats both = st;
  stats_merge(&both, &fast);
  report_fill(rep, &sum, all.moving, all.coasting, breaks, energies ? pair_e + wall_e : 0.0, &both);
  memcpy(s->closing_t, both.closing_t, sizeof s->closing_t);
  r->n_fine = n_fine;
  r->slow_contact_speed = sqrt(st.v_eq2);
  r->slow_contacts = st.contacts;
  s->primed = 1;
  s->dt_prev = dt;
  s->dt_fine_prev = h;
  return 0;
}

size_t sd_dem_mark_coasting(const sd_dem_model *m, sd_dem_arrays *a, double skin, double reach,
                            uint8_t *coast) {
  size_t n = a->n, np = a->n_pairs;
  /* how far a row can move while the marks hold: until the rebuild at most
   * skin / 2 from its place at the last build, so at most skin from here;
   * with a reach, also at most that (the caller's part of the bargain) */
  double lim = reach > 0.0 ? fmin(reach, skin) : skin;
  uint8_t *link = np ? malloc(np) : NULL;
  if (m->blade || !(skin > 0.0) || (np && !link)) {
    memset(coast, 0, n);
    free(link);
    return 0;
  }
  for (size_t i = 0; i < n; i++) {
    int ok = !(a->frozen && a->frozen[i]);
    double pos[3] = {a->x[i], a->y[i], a->z[i]}, ri = a->r[i];
    for (int ax = 0; ax < 3 && ok; ax++)
      if (m->wall[ax])
        ok = wall_gap(m, pos, ax, 0) - ri > lim && wall_gap(m, pos, ax, 1) - ri > lim;
    coast[i] = (uint8_t)ok;
  }
  /* listed pairs: in contact (or within a margin far above rounding) or near
   * (gap <= 2 lim: both rows moving lim could close it) and closing: neither
   * row coasts; near and not closing: both or neither (two coasting rows
   * feel only gravity, so their separation changes linearly and does not
   * shrink); farther: no constraint */
  for (size_t q = 0; q < np; q++) {
    size_t i = (size_t)a->pairs[q].i, j = (size_t)a->pairs[q].j;
    link[q] = 0;
    if (!(coast[i] | coast[j]))
      continue;
    double d[3];
    double d2 = sd_dem_field_separation(m, a, i, j, d), rs = a->r[i] + a->r[j];
    if (d2 > (rs + 2.0 * lim) * (rs + 2.0 * lim))
      continue;
    double closing =
        d[0] * (a->vx[i] - a->vx[j]) + d[1] * (a->vy[i] - a->vy[j]) + d[2] * (a->vz[i] - a->vz[j]);
    if (!(d2 > rs * rs * (1.0 + 1e-9)) || !(closing <= 0.0))
      coast[i] = coast[j] = 0;
    else
      link[q] = 1;
  }
  /* a linked partner that does not coast may move anyhow: so does not the row */
  for (int changed = 1; changed;) {
    changed = 0;
    for (size_t q = 0; q < np; q++) {
      size_t i = (size_t)a->pairs[q].i, j = (size_t)a->pairs[q].j;
      if (link[q] && coast[i] != coast[j]) {
        coast[i] = coast[j] = 0;
        changed = 1;
      }
    }
  }
  free(link);
  size_t count = 0;
  for (size_t i = 0; i < n; i++)
    count += coast[i];
  if (a->hx)
    for (size_t q = 0; q < np; q++) {
      size_t i = (size_t)a->pairs[q].i, j = (size_t)a->pairs[q].j;
      if (coast[i] | coast[j])
        a->hx[q] = a->hy[q] = a->hz[q] = 0.0;
    }
  return count;
}

double sd_dem_moved_bound(const sd_dem_model *m, double dt, const sd_dem_report *rep) {
  double extent = 0.0;
  for (int ax = 0; ax < 3; ax++)
    extent = fmax(extent, fmax(fabs(m->lo[ax]), fabs(m->hi[ax])));
  return dt * rep->max_drift_speed * (1.0 + 1e-12) + 8.0 * DBL_EPSILON * extent;
}

void sd_dem_min_radii(const sd_dem_model *m, const sd_dem_arrays *a, double *rmin) {
  for (int32_t k = 0; k < m->n_materials; k++)
    rmin[k] = INFINITY;
  for (size_t i = 0; i < a->n; i++) {
    int32_t k = a->mat[i];
    if (k >= 0 && k < m->n_materials && a->r[i] < rmin[k])
      rmin[k] = a->r[i];
  }
}

double sd_dem_stable_dt_for(const sd_dem_model *m, const double *rmin_of, double v_impact,
                            double fraction_collision, double fraction_rayleigh) {
  double best = INFINITY;
  /* the smallest particle of each material sets its limits */
  for (int32_t k = 0; k < m->n_materials; k++) {
    double rmin = rmin_of[k];
    if (!isfinite(rmin) || !(rmin > 0.0))
      continue;
    double mass = sd_dem_mass(m, rmin, k), m_star = 0.5 * mass, r_star = 0.5 * rmin;
    double t;
    if (m->law == SD_DEM_HERTZ) {
      const sd_dem_coef *c = &m->coef[k * m->n_materials + k];
      double kh = sd_dem_hertz_stiffness(c->e_star, r_star);
      t = fraction_collision * sd_dem_hertz_contact_time(m_star, kh, v_impact);
      /* a wall contact (R* = r, m* = m) is no faster than the pair at equal
       * speed, but its E* is twice as large: take it too */
      const sd_dem_coef *w = &m->wall_coef[k];
      double kw = sd_dem_hertz_stiffness(w->e_star, rmin);
      t = fmin(t, fraction_collision * sd_dem_hertz_contact_time(mass, kw, v_impact));
      const sd_dem_material *mt = &m->mat[k];
      if (isfinite(fraction_rayleigh))
        t = fmin(t, fraction_rayleigh *
                        sd_dem_rayleigh_time(rmin, mt->density, mt->youngs, mt->poisson));
    } else {
      double w0 = sqrt(m->linear_k / m_star);
      double z = m->linear_c / (2.0 * sqrt(m_star * m->linear_k));
      /* over-damped contacts: the damping rate c/m* limits an explicit step */
      double tc =
          z < 1.0 ? sd_dem_linear_contact_time(m_star, m->linear_k, m->linear_c) : SD_PI / w0;
      t = fraction_collision * tc;
      if (z > 0.5)
        t = fmin(t, fraction_collision * SD_PI * m_star / m->linear_c);
    }
    best = fmin(best, t);
  }
  return best;
}

double sd_dem_closing_dt(const sd_dem_model *m, const double *rmin_of, double time_to_contact,
                         double v_closing, double fraction_collision, double fraction_rayleigh) {
  return fmax(0.5 * fmax(0.0, time_to_contact),
              sd_dem_stable_dt_for(m, rmin_of, v_closing, fraction_collision, fraction_rayleigh));
}

double sd_dem_stable_dt(const sd_dem_model *m, const sd_dem_arrays *a, double v_impact,
                        double fraction_collision, double fraction_rayleigh) {
  double rmin[64];
  if (m->n_materials > 64)
    return NAN;
  sd_dem_min_radii(m, a, rmin);
  return sd_dem_stable_dt_for(m, rmin, v_impact, fraction_collision, fraction_rayleigh);
}

double sd_dem_max_overlap(const sd_dem_model *m, const sd_dem_arrays *a) {
  double worst = 0.0;
  for (size_t q = 0; q < a->n_pairs; q++) {
    size_t i = (size_t)a->pairs[q].i, j = (size_t)a->pairs[q].j;
    double sep[3];
    double d = sqrt(sd_dem_field_separation(m, a, i, j, sep)), rs = a->r[i] + a->r[j];
    if (d < rs)
      worst = fmax(worst, (rs - d) / fmin(a->r[i], a->r[j]));
  }
  for (size_t i = 0; i < a->n; i++) {
    double p[3] = {a->x[i], a->y[i], a->z[i]};
    for (int ax = 0; ax < 3; ax++)
      if (m->wall[ax]) {
        double g = fmin(p[ax] - m->lo[ax], m->hi[ax] - p[ax]);
        if (g < a->r[i])
          worst = fmax(worst, (a->r[i] - g) / a->r[i]);
      }
  }
  return worst;
}

double sd_dem_overlap_speed_for(const sd_dem_model *m, const double *rmin_of, double overlap_rel) {
  if (m->law != SD_DEM_HERTZ || !(overlap_rel > 0.0))
    return 0.0;
  double v = 0.0;
  for (int32_t k = 0; k < m->n_materials; k++) {
    double rmin = rmin_of[k];
    if (!isfinite(rmin))
      continue;
    double m_star = 0.5 * sd_dem_mass(m, rmin, k), r_star = 0.5 * rmin;
    double e_star = m->coef[k * m->n_materials + k].e_star;
    double delta = overlap_rel * rmin;
    double energy = 8.0 / 15.0 * e_star * sqrt(r_star) * pow(delta, 2.5);
    v = fmax(v, sqrt(2.0 * energy / m_star));
  }
  return v;
}

double sd_dem_overlap_speed(const sd_dem_model *m, const sd_dem_arrays *a, double overlap_rel) {
  double rmin[64];
  if (m->n_materials > 64)
    return NAN;
  sd_dem_min_radii(m, a, rmin);
  return sd_dem_overlap_speed_for(m, rmin, overlap_rel);
}

/* Rows that touch another row of the pair list or a wall (within a margin far
 * above rounding, so that grains stacked at exactly a diameter count). */
static uint8_t *touching_rows(const sd_dem_model *m, const sd_dem_arrays *a) {
  uint8_t *touch = calloc(a->n ? a->n : 1, 1);
  if (!touch)
    return NULL;
  const double margin = 1.0 + 1e-9;
  for (size_t q = 0; q < a->n_pairs; q++) {
    size_t i = (size_t)a->pairs[q].i, j = (size_t)a->pairs[q].j;
    double d[3], rs = a->r[i] + a->r[j];
    if (sd_dem_field_separation(m, a, i, j, d) <= rs * rs * margin)
      touch[i] = touch[j] = 1;
  }
  for (size_t i = 0; i < a->n; i++) {
    double pos[3] = {a->x[i], a->y[i], a->z[i]};
    for (int ax = 0; ax < 3; ax++)
      if (m->wall[ax])
        for (int side = 0; side < 2; side++)
          if (wall_gap(m, pos, ax, side) <= a->r[i] * margin)
            touch[i] = 1;
  }
  return touch;
}

size_t sd_dem_update_frozen(const sd_dem_model *m, sd_dem_arrays *a, double depth, double column,
                            double speed, double force_ratio) {
  if (!a->frozen || a->n == 0)
    return 0;
  /* column grid over x, y */
  double lo[2], ext[2];
  int64_t nc[2];
  for (int ax = 0; ax < 2; ax++) {
    lo[ax] = m->lo[ax];
    ext[ax] = m->hi[ax] - m->lo[ax];
    nc[ax] = (int64_t)(ext[ax] / column);
    if (nc[ax] < 1)
      nc[ax] = 1;
    if (nc[ax] > 4096)
      nc[ax] = 4096;
  }
  size_t ncol = (size_t)(nc[0] * nc[1]);
  double *top = malloc(ncol * sizeof *top);
  if (!top)
    return 0;
  for (size_t c = 0; c < ncol; c++)
    top[c] = -INFINITY;
  const double g_norm = sqrt(m->gravity[0] * m->gravity[0] + m->gravity[1] * m->gravity[1] +
                             m->gravity[2] * m->gravity[2]);
  int64_t *cell = malloc(a->n * sizeof *cell);
  uint8_t *touch = touching_rows(m, a);
  if (!cell || !touch) {
    free(top);
    free(cell);
    free(touch);
    return 0;
  }
  for (size_t i = 0; i < a->n; i++) {
    int64_t c[2];
    double p[2] = {a->x[i], a->y[i]};
    for (int ax = 0; ax < 2; ax++) {
      double s = floor((p[ax] - lo[ax]) / ext[ax] * (double)nc[ax]);
      c[ax] = s < 0.0 ? 0 : (s >= (double)nc[ax] ? nc[ax] - 1 : (int64_t)s);
    }
    cell[i] = c[1] * nc[0] + c[0];
    /* the surface of the bed: grains that touch something (the bed, however
     * much a landing layer shakes it); grains in free flight do not count,
     * else the bottom of a falling column would look deep. Taking resting
     * grains only (slow, small net force) let the surface drop to the frozen
     * ones whenever a layer landing on the bed shook its top, and thawed the
     * deep bed. */
    if (a->frozen[i] || touch[i])
      top[cell[i]] = fmax(top[cell[i]], a->z[i] + a->r[i]);
  }
  size_t frozen = 0;
  for (size_t i = 0; i < a->n; i++) {
    int64_t cx = cell[i] % nc[0], cy = cell[i] / nc[0];
    double surface = -INFINITY;
    for (int64_t oy = -1; oy <= 1; oy++)
      for (int64_t ox = -1; ox <= 1; ox++) {
        int64_t x = cx + ox, y = cy + oy;
        if (m->periodic[0])
          x = (x + nc[0]) % nc[0];
        if (m->periodic[1])
          y = (y + nc[1]) % nc[1];
        if (x < 0 || y < 0 || x >= nc[0] || y >= nc[1])
          continue;
        surface = fmax(surface, top[y * nc[0] + x]);
      }
    double v2 = a->vx[i] * a->vx[i] + a->vy[i] * a->vy[i] + a->vz[i] * a->vz[i];
    int deep = a->z[i] + a->r[i] < surface - depth;
    /* supported: it touches something and its net force is below a fraction
     * of its weight (a grain at rest in the air at the start of a fall is
     * slow and deep, but touches nothing and feels its whole weight) */
    double f2 = a->fx[i] * a->fx[i] + a->fy[i] * a->fy[i] + a->fz[i] * a->fz[i];
    double w = force_ratio * sd_dem_mass(m, a->r[i], a->mat[i]) * g_norm;
    int supported = touch[i] && (g_norm == 0.0 || f2 < w * w);
    if (a->frozen[i])
      a->frozen[i] = deep; /* thaw when the surface comes near */
    else
      a->frozen[i] = deep && supported && v2 < speed * speed;
    frozen += (size_t)a->frozen[i];
  }
  free(cell);
  free(top);
  free(touch);
  return frozen;
}

size_t sd_dem_outside_open(const sd_dem_model *m, const sd_dem_arrays *a, int64_t *rows) {
  size_t k = 0;
  int any_open = 0;
  for (int ax = 0; ax < 3; ax++)
    any_open |= !m->periodic[ax] && !m->wall[ax];
  if (!any_open)
    return 0;
  for (size_t i = 0; i < a->n; i++) {
    double p[3] = {a->x[i], a->y[i], a->z[i]};
    int out = 0;
    for (int ax = 0; ax < 3; ax++)
      if (!m->periodic[ax] && !m->wall[ax] &&
          (p[ax] < m->lo[ax] - a->r[i] || p[ax] > m->hi[ax] + a->r[i] || !isfinite(p[ax])))
        out = 1;
    if (out)
      rows[k++] = (int64_t)i;
  }
  return k;
}
