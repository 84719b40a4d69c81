/* Shared neighbour search: cell list with a Verlet skin, half list, pair
 * fields carried over by global-id key.
 *
 * Polydispersity. Binning by the largest cutoff makes a 10:1 mixture cost
 * ~1000 small particles per cell. Instead the cell edge h follows the
 * cutoff of a typical (median) particle, and each particle i looks only for
 * partners j that are not larger than itself (r_j < r_i, or equal radius and
 * a later place in the cell order): such a partner lies within 2 r_i + reach + skin, so i
 * searches floor(that / h) + 1 cells each way. Every unordered pair is found
 * exactly once, from its larger member, and small particles search a small
 * stencil (bench/neighbour measures this against binning by the largest
 * diameter).
 *
 * Periodic axes: positions are wrapped into the box for binning, distances
 * use the minimum image, and each cell of a stencil is visited at most once;
 * since the box is at least two cutoffs long, a pair has at most one image
 * within its cutoff. Walled and open axes: cells cover the particles'
 * bounding box, rows outside are clamped into the edge cells (clamping never
 * separates two rows by more cells than their distance).
 */
#include "pairs.h"

#include <math.h>
#include <slsdem/errors.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Never more cells than this many per particle (far-flung rows on an open
 * axis would otherwise ask for a huge grid). */
#define SD_CELLS_PER_PARTICLE 4
#define SD_MIN_CELLS 64

void sd_pairs_free(sd_pairs *pairs) {
  sd_field_set_free(&pairs->set);
  free(pairs->list);
  free(pairs->gid_lo);
  free(pairs->gid_hi);
  memset(pairs, 0, sizeof *pairs);
}

int sd_neighbour_init(sd_neighbour *nb, double skin) {
  memset(nb, 0, sizeof *nb);
  if (!(skin >= 0.0) || !isfinite(skin))
    return SLSDEM_ERR_INVALID;
  nb->skin = skin;
  return 0;
}

void sd_neighbour_free(sd_neighbour *nb) {
  free(nb->x0);
  free(nb->y0);
  free(nb->z0);
  free(nb->r0);
  free(nb->id0);
  free(nb->cell_head);
  free(nb->cell_next);
  free(nb->sx);
  free(nb->sy);
  free(nb->sz);
  free(nb->sr);
  free(nb->srow);
  free(nb->sgid);
  free(nb->scell);
  free(nb->hash);
  free(nb->apart);
  free(nb->apart_lo);
  free(nb->apart_hi);
  memset(nb, 0, sizeof *nb);
}

/* Minimum image that is right for any offset (rows need not be wrapped). */
static inline double min_image(double d, double length, int periodic) {
  if (!periodic)
    return d;
  double half = 0.5 * length;
  if (d > half) {
    if (d < 3.0 * half)
      return d - length; /* the common case, no libm call */
  } else if (d < -half) {
    if (d > -3.0 * half)
      return d + length;
  } else {
    return d;
  }
  return d - length * nearbyint(d / length);
}

/* The one pair predicate, shared by the cell search and the brute force so
 * both give the same set to the last bit. */
static inline int within(double dx, double dy, double dz, double cut) {
  return dx * dx + dy * dy + dz * dz < cut * cut;
}

static int grow(void **ptr, size_t *cap, size_t need, size_t elem) {
  if (need <= *cap)
    return 0;
  size_t c = *cap ? *cap : 64;
  while (c < need)
    c *= 2;
  void *q = realloc(*ptr, c * elem);
  if (!q)
    return SLSDEM_ERR_NOMEM;
  *ptr = q;
  *cap = c;
  return 0;
}

/* Room for need keyed pairs in list, gid_lo, gid_hi (capacity *cap). */
static int grow_keys(slsdem_pair **list, int64_t **gid_lo, int64_t **gid_hi, size_t *cap,
                     size_t need) {
  if (need <= *cap)
    return 0;
  size_t c = *cap ? *cap : 256;
  while (c < need)
    c *= 2;
  slsdem_pair *l = realloc(*list, c * sizeof *l);
  if (!l)
    return SLSDEM_ERR_NOMEM;
  *list = l;
  int64_t *a = realloc(*gid_lo, c * sizeof *a);
  if (!a)
    return SLSDEM_ERR_NOMEM;
  *gid_lo = a;
  int64_t *b = realloc(*gid_hi, c * sizeof *b);
  if (!b)
    return SLSDEM_ERR_NOMEM;
  *gid_hi = b;
  *cap = c;
  return 0;
}

static int grow_list(sd_pairs *pairs, size_t need) {
  return grow_keys(&pairs->list, &pairs->gid_lo, &pairs->gid_hi, &pairs->cap_list, need);
}

typedef struct views {
  const double *x, *y, *z, *r;
  const int64_t *id;
  size_t n;
} views;

static int get_views(const sd_particles *p, views *v) {
  sd_field *pos = sd_particles_field(p, "position");
  sd_field *rad = sd_particles_field(p, "radius");
  sd_field *id = sd_particles_field(p, "id");
  if (!pos || !rad || !id)
    return SLSDEM_ERR_INTERNAL;
  v->x = pos->data[0];
  v->y = pos->data[1];
  v->z = pos->data[2];
  v->r = rad->data[0];
  v->id = id->data[0];
  v->n = p->set.n;
  return 0;
}

static void box_of(const slsdem_scene *scene, double length[3], int periodic[3]) {
  for (int a = 0; a < 3; a++) {
    length[a] = scene->hi[a] - scene->lo[a];
    periodic[a] = scene->boundary[a] == SLSDEM_BOUNDARY_PERIODIC;
  }
}

static int check_box(const slsdem_scene *scene, double max_cut, char *why, size_t why_len) {
  static const char axis[3] = {'x', 'y', 'z'};
  for (int a = 0; a < 3; a++) {
    if (scene->boundary[a] != SLSDEM_BOUNDARY_PERIODIC)
      continue;
    double len = scene->hi[a] - scene->lo[a];
    if (!(len >= 2.0 * max_cut)) {
      snprintf(why, why_len,
               "periodic axis %c is %.6g m long, shorter than two of the largest pair cutoffs "
               "(2 x %.6g m = 2 x (2 x largest radius + reach + skin)); enlarge the domain along "
               "%c or make it a wall",
               axis[a], len, max_cut, axis[a]);
      return SLSDEM_ERR_INVALID;
    }
  }
  return 0;
}

static void add_key(slsdem_pair *list, int64_t *gid_lo, int64_t *gid_hi, size_t k, size_t i,
                    size_t j, const int64_t *id) {
  list[k].i = (slsdem_index)i;
  list[k].j = (slsdem_index)j;
  if (id[i] < id[j]) {
    gid_lo[k] = id[i];
    gid_hi[k] = id[j];
  } else {
    gid_lo[k] = id[j];
    gid_hi[k] = id[i];
  }
}

int sd_neighbour_brute_force(const sd_particles *p, const slsdem_scene *scene, double cutoff_gap,
                             sd_pairs *pairs) {
  views v;
  int rc = get_views(p, &v);
  if (rc)
    return rc;
  double len[3];
  int per[3];
  box_of(scene, len, per);
  double rmax = 0.0;
  for (size_t i = 0; i < v.n; i++)
    rmax = fmax(rmax, v.r[i]);
  char why[256];
  if (v.n > 0 && (rc = check_box(scene, 2.0 * rmax + cutoff_gap, why, sizeof why)) != 0)
    return rc;
  size_t np = 0;
  for (size_t i = 0; i < v.n; i++)
    for (size_t j = i + 1; j < v.n; j++) {
      double dx = min_image(v.x[j] - v.x[i], len[0], per[0]);
      double dy = min_image(v.y[j] - v.y[i], len[1], per[1]);
      double dz = min_image(v.z[j] - v.z[i], len[2], per[2]);
      if (within(dx, dy, dz, v.r[i] + v.r[j] + cutoff_gap)) {
        if ((rc = grow_list(pairs, np + 1)) != 0)
          return rc;
        add_key(pairs->list, pairs->gid_lo, pairs->gid_hi, np++, i, j, v.id);
      }
    }
  pairs->set.n = np;
  return 0;
}

static void moved_reset(sd_neighbour *nb) {
  nb->moved_since = 0.0;
  nb->moved_reports = 0;
  nb->moved_known = 1;
  nb->skipped = 0;
}

void sd_neighbour_moved(sd_neighbour *nb, double distance) {
  if (!(distance >= 0.0) || !isfinite(distance)) {
    nb->moved_known = 0;
    return;
  }
  nb->moved_since += distance;
  nb->moved_last = distance;
  nb->moved_reports++;
}

void sd_neighbour_moved_unknown(sd_neighbour *nb) { nb->moved_known = 0; }

int sd_neighbour_needs_rebuild(sd_neighbour *nb, const sd_particles *p) {
  if (nb->builds == 0 || p->set.n != nb->n0)
    return 1;
  /* a pair's gap shrinks by at most the two displacements plus the two
   * radius growths, so both count against skin/2; the growth expected before
   * the next check is taken off, so that no pair can close its gap between
   * two checks; the next step may move a quarter more than the last (a step
   * that grows). With the hooks' bounds, every row has moved at most
   * disp_last + moved_since, and the last hook's bound is at least the growth
   * of the largest displacement: when that passes, so would a scan that took
   * the bound for the growth. */
  if (nb->moved_known && nb->moved_reports > 0 &&
      nb->disp_last + nb->moved_since + 1.25 * nb->moved_last <= 0.5 * nb->skin) {
    nb->checks_skipped++;
    nb->skipped = 1;
    return 0;
  }
  const int after_skip = nb->skipped && nb->moved_known;
  views v;
  if (get_views(p, &v) != 0)
    return 1;
  nb->checks_scanned++;
  /* after skipped checks, the last growth the scans saw is stale: the last
   * hook's bound stands for it */
  double growth = after_skip ? nb->moved_last : nb->disp_growth;
  double limit = 0.5 * nb->skin - 1.25 * growth;
  double limit2 = limit > 0.0 ? limit * limit : -1.0;
  double dmax2 = 0.0, dmax = 0.0;
  int rebuild = 0;
  /* this check runs before every sub-step: on large sets the rows are split
   * among the threads (a maximum does not depend on the order) and the scan
   * does not stop at the first row that moved too far */
#pragma omp parallel for schedule(static) reduction(max                                            \
                                                    : dmax, dmax2)                                 \
    reduction(|                                                                                    \
              : rebuild) if (v.n > 8192)
  for (size_t i = 0; i < v.n; i++) {
    if (rebuild)
      continue;
    if (v.id[i] != nb->id0[i]) {
      rebuild = 1;
      continue;
    }
    double dx = min_image(v.x[i] - nb->x0[i], nb->length[0], nb->periodic[0]);
    double dy = min_image(v.y[i] - nb->y0[i], nb->length[1], nb->periodic[1]);
    double dz = min_image(v.z[i] - nb->z0[i], nb->length[2], nb->periodic[2]);
    double d2 = dx * dx + dy * dy + dz * dz;
    double grow_r = v.r[i] - nb->r0[i];
    if (grow_r > 0.0) { /* rare: a growing grain (sintering) */
      double d = sqrt(d2) + grow_r;
      if (!(d <= limit)) /* NaN positions also force a rebuild */
        rebuild = 1;
      else
        dmax = d > dmax ? d : dmax;
    } else if (!(d2 <= limit2)) /* squared distances: no square root per particle */
      rebuild = 1;
    else
      dmax2 = d2 > dmax2 ? d2 : dmax2;
  }
  if (rebuild)
    return 1;
  dmax = fmax(dmax, sqrt(dmax2));
  nb->disp_growth = after_skip ? nb->moved_last : fmax(0.0, dmax - nb->disp_last);
  nb->disp_last = dmax;
  moved_reset(nb); /* the scan is the truth: the bounds start again from it */
  return 0;
}

/* Room for need pairs that do not touch, kept apart during the search. */
static int grow_apart(sd_neighbour *nb, size_t need) {
  return grow_keys(&nb->apart, &nb->apart_lo, &nb->apart_hi, &nb->apart_cap, need);
}

/* Median of up to 1025 evenly strided radii: the typical particle's size. */
static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double typical_radius(const views *v) {
  double sample[1025];
  size_t stride = v->n / 1025 + 1, m = 0;
  for (size_t i = 0; i < v->n && m < 1025; i += stride)
    sample[m++] = v->r[i];
  qsort(sample, m, sizeof *sample, cmp_double);
  return sample[m / 2];
}

static inline uint64_t key_hash(int64_t lo, int64_t hi) {
  uint64_t h = (uint64_t)lo * 0x9E3779B97F4A7C15ull ^ ((uint64_t)hi + 0x632BE59BD9B4E019ull);
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 32;
  return h;
}

/* Moves pair-field rows from the old list (keys old_lo/old_hi, n_old rows in
 * pairs->set) to the new list (keys in pairs). */
static int carry_over(sd_neighbour *nb, sd_pairs *pairs, const int64_t *old_lo,
                      const int64_t *old_hi, size_t n_old, size_t n_new) {
  sd_field_set *set = &pairs->set;
  size_t cap = 16;
  while (cap < 2 * n_old + 1)
    cap *= 2;
  int rc = grow((void **)&nb->hash, &nb->hash_cap, cap, sizeof *nb->hash);
  if (rc)
    return rc;
  int64_t *table = nb->hash;
  for (size_t k = 0; k < cap; k++)
    table[k] = -1;
  uint64_t mask = cap - 1;
  for (size_t k = 0; k < n_old; k++) {
    uint64_t s = key_hash(old_lo[k], old_hi[k]) & mask;
    while (table[s] >= 0)
      s = (s + 1) & mask;
    table[s] = (int64_t)k;
  }
  /* row n_old of the old set is a fresh row holding the initial values */
  set->n = n_old;
  if ((rc = sd_field_set_resize(set, n_old + 1)) != 0 ||
      (rc = sd_field_set_reserve(set, n_new > n_old + 1 ? n_new : n_old + 1)) != 0)
    return rc;
  size_t *perm = malloc((n_new ? n_new : 1) * sizeof *perm);
  if (!perm)
    return SLSDEM_ERR_NOMEM;
  for (size_t k = 0; k < n_new; k++) {
    int64_t lo = pairs->gid_lo[k], hi = pairs->gid_hi[k];
    uint64_t s = key_hash(lo, hi) & mask;
    perm[k] = n_old;
    while (table[s] >= 0) {
      int64_t o = table[s];
      if (old_lo[o] == lo && old_hi[o] == hi) {
        perm[k] = (size_t)o;
        break;
      }
      s = (s + 1) & mask;
    }
  }
  rc = sd_field_set_permute(set, perm, n_new);
  free(perm);
  return rc;
}

static int remember(sd_neighbour *nb, const views *v) {
  size_t n = v->n, cap = nb->n0 > n ? nb->n0 : n;
  double *x0 = realloc(nb->x0, (cap ? cap : 1) * sizeof *x0);
  if (x0)
    nb->x0 = x0;
  double *y0 = realloc(nb->y0, (cap ? cap : 1) * sizeof *y0);
  if (y0)
    nb->y0 = y0;
  double *z0 = realloc(nb->z0, (cap ? cap : 1) * sizeof *z0);
  if (z0)
    nb->z0 = z0;
  double *r0 = realloc(nb->r0, (cap ? cap : 1) * sizeof *r0);
  if (r0)
    nb->r0 = r0;
  int64_t *id0 = realloc(nb->id0, (cap ? cap : 1) * sizeof *id0);
  if (id0)
    nb->id0 = id0;
  if (!x0 || !y0 || !z0 || !r0 || !id0)
    return SLSDEM_ERR_NOMEM;
  memcpy(nb->x0, v->x, n * sizeof(double));
  memcpy(nb->y0, v->y, n * sizeof(double));
  memcpy(nb->z0, v->z, n * sizeof(double));
  memcpy(nb->r0, v->r, n * sizeof(double));
  memcpy(nb->id0, v->id, n * sizeof(int64_t));
  nb->n0 = n;
  return 0;
}

int sd_neighbour_build(sd_neighbour *nb, const sd_particles *p, const slsdem_scene *scene,
                       sd_pairs *pairs) {
  views v;
  int rc = get_views(p, &v);
  if (rc)
    return rc;
  nb->why[0] = '\0';
  int64_t *ax[3] = {NULL, NULL, NULL}; /* stencil cells per axis */
  size_t n = v.n;
  double gap = nb->reach + nb->skin;
  double rmax = 0.0;
  double bmin[3] = {INFINITY, INFINITY, INFINITY}, bmax[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(v.x[i]) || !isfinite(v.y[i]) || !isfinite(v.z[i]) || !(v.r[i] >= 0.0) ||
        !isfinite(v.r[i])) {
      snprintf(nb->why, sizeof nb->why,
               "particle %lld (row %zu) has a non-finite position or an invalid radius",
               (long long)v.id[i], i);
      return SLSDEM_ERR_NUMERIC;
    }
    rmax = fmax(rmax, v.r[i]);
    bmin[0] = fmin(bmin[0], v.x[i]);
    bmax[0] = fmax(bmax[0], v.x[i]);
    bmin[1] = fmin(bmin[1], v.y[i]);
    bmax[1] = fmax(bmax[1], v.y[i]);
    bmin[2] = fmin(bmin[2], v.z[i]);
    bmax[2] = fmax(bmax[2], v.z[i]);
  }
  box_of(scene, nb->length, nb->periodic);
  if (n > 0 && (rc = check_box(scene, 2.0 * rmax + gap, nb->why, sizeof nb->why)) != 0)
    return rc;

  /* keep the old keys for the carry-over */
  size_t n_old = pairs->set.n;
  int need_carry = pairs->set.n_fields > 0 && n_old > 0;
  int64_t *old_lo = NULL, *old_hi = NULL;
  if (need_carry) {
    old_lo = pairs->gid_lo;
    old_hi = pairs->gid_hi;
    pairs->gid_lo = malloc(pairs->cap_list * sizeof *pairs->gid_lo);
    pairs->gid_hi = malloc(pairs->cap_list * sizeof *pairs->gid_hi);
    if (!pairs->gid_lo || !pairs->gid_hi) {
      free(pairs->gid_lo);
      free(pairs->gid_hi);
      pairs->gid_lo = old_lo;
      pairs->gid_hi = old_hi;
      return SLSDEM_ERR_NOMEM;
    }
  }

  /* cell grid */
  /* the 1e-10 keeps the typical particle's stencil at one cell each way
   * (range / h just below 1) */
  double h =
      n > 0 ? (2.0 * (nb->bin_by_largest ? rmax : typical_radius(&v)) + gap) * (1.0 + 1e-10) : 1.0;
  if (!(h > 0.0))
    h = fmax(2.0 * rmax + gap, 1e-300);
  double origin[3], cell[3];
  int64_t nc[3];
  size_t max_cells =
      SD_CELLS_PER_PARTICLE * n > SD_MIN_CELLS ? SD_CELLS_PER_PARTICLE * n : SD_MIN_CELLS;
  for (;;) {
    double total = 1.0;
    for (int a = 0; a < 3; a++) {
      if (nb->periodic[a]) {
        origin[a] = scene->lo[a];
        nc[a] = (int64_t)floor(nb->length[a] / h);
        if (nc[a] < 1)
          nc[a] = 1;
        cell[a] = nb->length[a] / (double)nc[a];
      } else {
        origin[a] = n > 0 ? bmin[a] : 0.0;
        double ext = n > 0 ? bmax[a] - bmin[a] : 0.0;
        nc[a] = (int64_t)fmin(floor(ext / h) + 1.0, 1e15);
        cell[a] = h;
      }
      total *= (double)nc[a];
    }
    if (total <= (double)max_cells)
      break;
    h *= 1.25 * cbrt(total / (double)max_cells);
  }
  size_t n_cells = (size_t)(nc[0] * nc[1] * nc[2]);
  for (int a = 0; a < 3; a++) {
    nb->cell_size[a] = cell[a];
    nb->n_cells[a] = nc[a];
  }

  /* counting sort of the rows by cell */
  if ((rc = grow((void **)&nb->cell_head, &nb->n_cells_cap, n_cells + 1, sizeof(int64_t))) ||
      (rc = grow((void **)&nb->cell_next, &nb->n_next_cap, n + 1, sizeof(int64_t))))
    goto fail;
  {
    size_t cap = nb->n_sorted_cap, c2 = cap, c3 = cap, c4 = cap, c5 = cap, c6 = cap, c7 = cap;
    if ((rc = grow((void **)&nb->sx, &cap, n + 1, sizeof(double))) ||
        (rc = grow((void **)&nb->sy, &c2, n + 1, sizeof(double))) ||
        (rc = grow((void **)&nb->sz, &c3, n + 1, sizeof(double))) ||
        (rc = grow((void **)&nb->sr, &c4, n + 1, sizeof(double))) ||
        (rc = grow((void **)&nb->srow, &c5, n + 1, sizeof(int64_t))) ||
        (rc = grow((void **)&nb->sgid, &c6, n + 1, sizeof(int64_t))) ||
        (rc = grow((void **)&nb->scell, &c7, n + 1, sizeof(int64_t))))
      goto fail;
    nb->n_sorted_cap = cap;
  }
  int64_t *head = nb->cell_head;
  memset(head, 0, (n_cells + 1) * sizeof *head);
  for (size_t i = 0; i < n; i++) {
    double u[3] = {v.x[i], v.y[i], v.z[i]};
    int64_t c[3];
    for (int a = 0; a < 3; a++) {
      double s = (u[a] - origin[a]) / cell[a];
      if (nb->periodic[a])
        s -= (double)nc[a] * floor(s / (double)nc[a]);
      double f = floor(s);
      c[a] = f < 0.0 ? 0 : (f >= (double)nc[a] ? nc[a] - 1 : (int64_t)f);
      if (nb->periodic[a] && f >= (double)nc[a])
        c[a] = 0; /* s rounded up to nc: that is the lower edge again */
    }
    int64_t ci = (c[2] * nc[1] + c[1]) * nc[0] + c[0];
    nb->scell[i] = ci;
    head[ci + 1]++;
  }
  for (size_t c = 0; c < n_cells; c++)
    head[c + 1] += head[c];
  {
    /* scatter: cell_next lists the rows of each cell contiguously */
    int64_t *fill = malloc((n_cells + 1) * sizeof *fill);
    if (!fill) {
      rc = SLSDEM_ERR_NOMEM;
      goto fail;
    }
    memcpy(fill, head, (n_cells + 1) * sizeof *fill);
    for (size_t i = 0; i < n; i++) {
      int64_t s = fill[nb->scell[i]]++;
      nb->cell_next[s] = (int64_t)i;
    }
    free(fill);
  }
  for (size_t s = 0; s < n; s++) {
    size_t i = (size_t)nb->cell_next[s];
    nb->sx[s] = v.x[i];
    nb->sy[s] = v.y[i];
    nb->sz[s] = v.z[i];
    nb->sr[s] = v.r[i];
    nb->srow[s] = (int64_t)i;
    nb->sgid[s] = v.id[i];
  }

  /* the search: from each row, its partners that are not larger */
  {
    /* stencil scratch, sized for the largest particle */
    size_t most = 1;
    for (int a = 0; a < 3; a++) {
      size_t m = (size_t)(2 * ((int64_t)((2.0 * rmax + gap) / cell[a] * (1.0 + 1e-12)) + 1) + 1);
      if (m > (size_t)nc[a] && nb->periodic[a])
        m = (size_t)nc[a];
      most = m > most ? m : most;
    }
    for (int a = 0; a < 3; a++)
      if (!(ax[a] = malloc(most * sizeof *ax[a]))) {
        rc = SLSDEM_ERR_NOMEM;
        goto fail;
      }
  }
  size_t np = 0, n_apart = 0; /* pairs that touch, in the list; pairs that do not, apart */
  for (int64_t cz = 0; cz < nc[2]; cz++)
    for (int64_t cy = 0; cy < nc[1]; cy++)
      for (int64_t cx = 0; cx < nc[0]; cx++) {
        int64_t ci = (cz * nc[1] + cy) * nc[0] + cx;
        int64_t cc[3] = {cx, cy, cz};
        for (int64_t s = head[ci]; s < head[ci + 1]; s++) {
          double xi = nb->sx[s], yi = nb->sy[s], zi = nb->sz[s], ri = nb->sr[s];
          double range = 2.0 * ri + gap;
          /* per axis: the distinct cells of the stencil */
          int64_t lo[3], cnt[3];
          for (int a = 0; a < 3; a++) {
            /* floor(x) + 1 >= ceil(x), and the 1e-12 covers a ratio that
             * rounding put just below an integer */
            int64_t k = (int64_t)(range / cell[a] * (1.0 + 1e-12)) + 1;
            if (nb->periodic[a]) {
              if (2 * k + 1 >= nc[a]) {
                lo[a] = 0;
                cnt[a] = nc[a];
              } else {
                lo[a] = cc[a] - k;
                cnt[a] = 2 * k + 1;
              }
            } else {
              int64_t a0 = cc[a] - k < 0 ? 0 : cc[a] - k;
              int64_t a1 = cc[a] + k >= nc[a] ? nc[a] - 1 : cc[a] + k;
              lo[a] = a0;
              cnt[a] = a1 - a0 + 1;
            }
          }
          /* wrapped cell coordinates of the stencil, per axis */
          for (int a = 0; a < 3; a++) {
            for (int64_t o = 0; o < cnt[a]; o++) {
              int64_t c = lo[a] + o;
              if (c < 0)
                c += nc[a];
              else if (c >= nc[a])
                c -= nc[a];
              ax[a][o] = c;
            }
          }
          for (int64_t oz = 0; oz < cnt[2]; oz++)
            for (int64_t oy = 0; oy < cnt[1]; oy++) {
              int64_t row = (ax[2][oz] * nc[1] + ax[1][oy]) * nc[0];
              for (int64_t ox = 0; ox < cnt[0]; ox++) {
                int64_t cj = row + ax[0][ox];
                for (int64_t t = head[cj]; t < head[cj + 1]; t++) {
                  double rj = nb->sr[t];
                  if (rj > ri || (rj == ri && t <= s))
                    continue;
                  double dx = min_image(nb->sx[t] - xi, nb->length[0], nb->periodic[0]);
                  double dy = min_image(nb->sy[t] - yi, nb->length[1], nb->periodic[1]);
                  double dz = min_image(nb->sz[t] - zi, nb->length[2], nb->periodic[2]);
                  if (!within(dx, dy, dz, ri + rj + gap))
                    continue;
                  /* rows in ascending order: i < j */
                  size_t a = (size_t)nb->srow[s], b = (size_t)nb->srow[t];
                  size_t lo = a < b ? a : b, hi = a < b ? b : a;
                  if (within(dx, dy, dz, ri + rj)) {
                    if (np + 1 > pairs->cap_list && (rc = grow_list(pairs, np + 1)) != 0)
                      goto fail;
                    add_key(pairs->list, pairs->gid_lo, pairs->gid_hi, np++, lo, hi, v.id);
                  } else {
                    if (n_apart + 1 > nb->apart_cap && (rc = grow_apart(nb, n_apart + 1)) != 0)
                      goto fail;
                    add_key(nb->apart, nb->apart_lo, nb->apart_hi, n_apart++, lo, hi, v.id);
                  }
                }
              }
            }
        }
      }

  for (int a = 0; a < 3; a++) {
    free(ax[a]);
    ax[a] = NULL;
  }
  /* the pairs that touch first, then the others, each group in the order of
   * the search: a contact loop tests every listed pair for contact, and with
   * the two groups apart its test goes the same way for long runs of pairs
   * and is predicted (on a resting bed, which keeps its contacts between
   * rebuilds, the thesis bed's contact step took a tenth less time). The
   * order depends only on the positions of the build; a checkpoint keeps it. */
  nb->touching = np;
  if (np + n_apart > pairs->cap_list && (rc = grow_list(pairs, np + n_apart)) != 0)
    goto fail;
  if (n_apart > 0) {
    memcpy(pairs->list + np, nb->apart, n_apart * sizeof *pairs->list);
    memcpy(pairs->gid_lo + np, nb->apart_lo, n_apart * sizeof *pairs->gid_lo);
    memcpy(pairs->gid_hi + np, nb->apart_hi, n_apart * sizeof *pairs->gid_hi);
  }
  np += n_apart;
  if (need_carry) {
    if ((rc = carry_over(nb, pairs, old_lo, old_hi, n_old, np)) != 0)
      goto fail;
  } else if ((rc = sd_field_set_resize(&pairs->set, np)) != 0) {
    goto fail;
  }
  pairs->set.n = np;
  free(old_lo);
  free(old_hi);
  if ((rc = remember(nb, &v)) != 0)
    return rc;
  nb->disp_last = 0.0; /* disp_growth is kept: the speeds have not changed */
  moved_reset(nb);
  nb->builds++;
  return 0;

fail:
  for (int a = 0; a < 3; a++)
    free(ax[a]);
  if (need_carry) {
    free(old_lo);
    free(old_hi);
  }
  pairs->set.n = 0;
  nb->n0 = 0;
  nb->builds = 0; /* forces a rebuild */
  if (!nb->why[0])
    snprintf(nb->why, sizeof nb->why, "%s", slsdem_status_text(rc));
  return rc;
}
