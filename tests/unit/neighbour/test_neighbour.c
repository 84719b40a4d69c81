/* Neighbour list: the cell search gives exactly the brute-force pair set
 * (polydisperse 10:1, periodic, walled, open, 0/1/2 particles, rows on the
 * periodic boundary); pair fields follow their pair across a rebuild after
 * the rows are permuted and moved; the rebuild criterion, and that it rebuilds
 * one step early for grains at constant speed (no pair closes unlisted). */
#include "pairs.h"
#include "sd_test.h"
#include <math.h>
#include <slsdem/errors.h>
#include <slsdem/random.h>
#include <stdlib.h>
#include <string.h>

typedef struct key {
  int64_t lo, hi;
} key;

static int cmp_key(const void *a, const void *b) {
  const key *x = a, *y = b;
  if (x->lo != y->lo)
    return x->lo < y->lo ? -1 : 1;
  return (x->hi > y->hi) - (x->hi < y->hi);
}

static key *sorted_keys(const sd_pairs *pr) {
  key *k = malloc((pr->set.n + 1) * sizeof *k);
  for (size_t q = 0; q < pr->set.n; q++) {
    k[q].lo = pr->gid_lo[q];
    k[q].hi = pr->gid_hi[q];
  }
  qsort(k, pr->set.n, sizeof *k, cmp_key);
  return k;
}

/* Checks the list's own consistency and that it equals the reference set. */
static void check_same_pairs(const sd_particles *p, const sd_pairs *got, const sd_pairs *ref,
                             const char *what) {
  const int64_t *id = sd_particles_field(p, "id")->data[0];
  int bad_key = 0, bad_rows = 0;
  for (size_t q = 0; q < got->set.n; q++) {
    slsdem_pair pq = got->list[q];
    if (!(got->gid_lo[q] < got->gid_hi[q]))
      bad_key++;
    int64_t a = id[pq.i], b = id[pq.j];
    if (pq.i == pq.j || !((a == got->gid_lo[q] && b == got->gid_hi[q]) ||
                          (b == got->gid_lo[q] && a == got->gid_hi[q])))
      bad_rows++;
  }
  CHECK(bad_key == 0);
  CHECK(bad_rows == 0);
  if (got->set.n != ref->set.n)
    fprintf(stderr, "%s: %zu pairs, brute force %zu\n", what, got->set.n, ref->set.n);
  CHECK(got->set.n == ref->set.n);
  key *a = sorted_keys(got), *b = sorted_keys(ref);
  int dup = 0, diff = 0;
  for (size_t q = 0; q + 1 < got->set.n; q++)
    if (cmp_key(&a[q], &a[q + 1]) == 0)
      dup++;
  size_t m = got->set.n < ref->set.n ? got->set.n : ref->set.n;
  for (size_t q = 0; q < m; q++)
    if (cmp_key(&a[q], &b[q]) != 0)
      diff++;
  if (dup || diff)
    fprintf(stderr, "%s: %d duplicate pairs, %d differ from brute force\n", what, dup, diff);
  CHECK(dup == 0);
  CHECK(diff == 0);
  free(a);
  free(b);
}

/* The list holds the pairs that touch (brute force with no gap) first, then
 * the others (check_same_pairs: no pair twice, so none of the first group
 * comes again). */
static void check_touching_first(const sd_particles *p, const slsdem_scene *sc,
                                 const sd_neighbour *nb, const sd_pairs *got, const char *what) {
  sd_pairs touch;
  memset(&touch, 0, sizeof touch);
  CHECK(sd_neighbour_brute_force(p, sc, 0.0, &touch) == 0);
  if (nb->touching != touch.set.n)
    fprintf(stderr, "%s: %zu pairs listed as touching, brute force %zu\n", what, nb->touching,
            touch.set.n);
  CHECK(nb->touching == touch.set.n);
  CHECK(nb->touching <= got->set.n);
  sd_pairs head = *got;
  head.set.n = nb->touching <= got->set.n ? nb->touching : got->set.n;
  key *a = sorted_keys(&head), *b = sorted_keys(&touch);
  size_t diff = 0;
  for (size_t q = 0; q < head.set.n && q < touch.set.n; q++)
    diff += cmp_key(&a[q], &b[q]) != 0;
  if (diff)
    fprintf(stderr, "%s: %zu of the first pairs do not touch\n", what, diff);
  CHECK(diff == 0);
  free(a);
  free(b);
  sd_pairs_free(&touch);
}

static sd_field *pos(sd_particles *p) { return sd_particles_field(p, "position"); }

/* n particles, radii log-uniform in [rmin, 10 rmin] plus a few of exactly
 * rmin and 10 rmin, uniform in the box widened by margin on every side. */
static void fill_random(sd_particles *p, size_t n, const slsdem_scene *sc, double rmin,
                        double margin, uint64_t seed) {
  size_t first;
  sd_particles_append(p, n, &first);
  double *x = pos(p)->data[0], *y = pos(p)->data[1], *z = pos(p)->data[2];
  double *r = sd_particles_field(p, "radius")->data[0];
  slsdem_rng g;
  slsdem_rng_init(&g, seed, 7, 0);
  for (size_t i = first; i < first + n; i++) {
    x[i] = sc->lo[0] - margin + slsdem_rng_u01(&g) * (sc->hi[0] - sc->lo[0] + 2 * margin);
    y[i] = sc->lo[1] - margin + slsdem_rng_u01(&g) * (sc->hi[1] - sc->lo[1] + 2 * margin);
    z[i] = sc->lo[2] - margin + slsdem_rng_u01(&g) * (sc->hi[2] - sc->lo[2] + 2 * margin);
    double u = slsdem_rng_u01(&g);
    r[i] = i % 17 == 0 ? 10 * rmin : (i % 13 == 0 ? rmin : rmin * pow(10.0, u));
  }
}

static slsdem_scene box(double l, slsdem_boundary bx, slsdem_boundary by, slsdem_boundary bz) {
  slsdem_scene s;
  memset(&s, 0, sizeof s);
  for (int a = 0; a < 3; a++) {
    s.lo[a] = -0.5 * l + 0.1 * a;
    s.hi[a] = s.lo[a] + l * (1.0 + 0.2 * a);
  }
  s.boundary[0] = bx;
  s.boundary[1] = by;
  s.boundary[2] = bz;
  return s;
}

static void compare_case(const slsdem_scene *sc, size_t n, double rmin, double margin, double reach,
                         double skin, uint64_t seed, const char *what) {
  sd_particles p;
  sd_particles_init(&p);
  fill_random(&p, n, sc, rmin, margin, seed);
  sd_neighbour nb;
  CHECK(sd_neighbour_init(&nb, skin) == 0);
  nb.reach = reach;
  sd_pairs got, ref;
  memset(&got, 0, sizeof got);
  memset(&ref, 0, sizeof ref);
  int rc = sd_neighbour_build(&nb, &p, sc, &got);
  if (rc)
    fprintf(stderr, "%s: build failed: %s\n", what, nb.why);
  CHECK(rc == 0);
  CHECK(sd_neighbour_brute_force(&p, sc, reach + skin, &ref) == 0);
  check_same_pairs(&p, &got, &ref, what);
  check_touching_first(&p, sc, &nb, &got, what);
  fprintf(stderr, "%s: %zu particles, %zu pairs, %zu touching\n", what, n, ref.set.n, nb.touching);
  if (n >= 500)
    CHECK(ref.set.n > n / 10); /* the case really has pairs to find */
  CHECK(sd_neighbour_needs_rebuild(&nb, &p) == 0);
  /* binning by the largest cutoff finds the same set */
  nb.bin_by_largest = 1;
  CHECK(sd_neighbour_build(&nb, &p, sc, &got) == 0);
  check_same_pairs(&p, &got, &ref, what);
  check_touching_first(&p, sc, &nb, &got, what);
  sd_pairs_free(&got);
  sd_pairs_free(&ref);
  sd_neighbour_free(&nb);
  sd_particles_free(&p);
}

static void test_random_sets(void) {
  const slsdem_boundary P = SLSDEM_BOUNDARY_PERIODIC, W = SLSDEM_BOUNDARY_WALL,
                        O = SLSDEM_BOUNDARY_OPEN;
  /* box edge 1, smallest radius 0.004, largest 0.04: cutoffs up to ~0.1 */
  slsdem_scene s = box(1.0, P, P, P);
  compare_case(&s, 3000, 0.004, 0.0, 0.002, 0.003, 1, "periodic 10:1");
  compare_case(&s, 3000, 0.004, 0.05, 0.0, 0.003, 2, "periodic 10:1, rows outside the box");
  s = box(1.0, W, W, W);
  compare_case(&s, 3000, 0.004, 0.0, 0.002, 0.003, 3, "walled 10:1");
  compare_case(&s, 3000, 0.004, 0.2, 0.0, 0.001, 4, "walled 10:1, rows beyond the walls");
  s = box(1.0, P, W, O);
  compare_case(&s, 3000, 0.004, 0.0, 0.0, 0.003, 5, "mixed periodic/wall/open");
  s = box(1.0, O, P, P);
  compare_case(&s, 3000, 0.004, 0.5, 0.01, 0.003, 6, "open x, far rows");
  /* dense, monodisperse-ish: many pairs per particle */
  s = box(0.3, P, P, W);
  compare_case(&s, 3000, 0.003, 0.0, 0.0, 0.002, 7, "dense periodic");
  /* a periodic axis exactly two cutoffs long */
  s = box(1.0, P, P, P);
  s.hi[0] = s.lo[0] + 2.0 * (2 * 0.04 + 0.003);
  compare_case(&s, 500, 0.004, 0.0, 0.0, 0.003, 8, "periodic axis of two cutoffs");
  for (size_t n = 0; n <= 2; n++) {
    s = box(0.2, P, P, P);
    compare_case(&s, n, 0.004, 0.0, 0.0, 0.003, 9 + n, "tiny periodic");
    s = box(0.05, W, O, W);
    compare_case(&s, n, 0.004, 0.0, 0.0, 0.003, 12 + n, "tiny walled");
  }
}

/* Rows exactly on the periodic faces: x = lo and x = hi are the same plane. */
static void test_boundary_rows(void) {
  slsdem_scene s =
      box(1.0, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC);
  sd_particles p;
  sd_particles_init(&p);
  size_t first;
  sd_particles_append(&p, 8, &first);
  double *x = pos(&p)->data[0], *y = pos(&p)->data[1], *z = pos(&p)->data[2];
  double *r = sd_particles_field(&p, "radius")->data[0];
  double cx = 0.5 * (s.lo[0] + s.hi[0]), cy = 0.5 * (s.lo[1] + s.hi[1]),
         cz = 0.5 * (s.lo[2] + s.hi[2]);
  /* 0 on the lower x face, 1 on the upper x face (same point: a pair) */
  double px[8] = {s.lo[0], s.hi[0], s.lo[0] + 0.004, s.hi[0] - 0.004, cx, cx, s.lo[0], s.hi[0]};
  double py[8] = {cy, cy + 0.005, cy, cy, s.lo[1], s.hi[1], s.lo[1], s.hi[1]};
  double pz[8] = {cz, cz, cz + 0.3, cz + 0.3, cz - 0.3, cz - 0.3, s.lo[2], s.hi[2]};
  for (int i = 0; i < 8; i++) {
    x[i] = px[i];
    y[i] = py[i];
    z[i] = pz[i];
    r[i] = 0.005;
  }
  sd_neighbour nb;
  sd_neighbour_init(&nb, 0.001);
  sd_pairs got, ref;
  memset(&got, 0, sizeof got);
  memset(&ref, 0, sizeof ref);
  CHECK(sd_neighbour_build(&nb, &p, &s, &got) == 0);
  CHECK(sd_neighbour_brute_force(&p, &s, 0.001, &ref) == 0);
  check_same_pairs(&p, &got, &ref, "rows on the periodic faces");
  /* expected: (0,1), (2,3), (4,5), (6,7): each across a face */
  CHECK(got.set.n == 4);
  sd_pairs_free(&got);
  sd_pairs_free(&ref);
  sd_neighbour_free(&nb);
  sd_particles_free(&p);
}

static void test_too_small_box(void) {
  slsdem_scene s = box(0.1, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_WALL, SLSDEM_BOUNDARY_WALL);
  sd_particles p;
  sd_particles_init(&p);
  fill_random(&p, 10, &s, 0.004, 0.0, 3);
  sd_field_real(sd_particles_field(&p, "radius"), 0)[0] = 0.03; /* cutoff 0.061 > 0.1 / 2 */
  sd_neighbour nb;
  sd_neighbour_init(&nb, 0.001);
  sd_pairs got;
  memset(&got, 0, sizeof got);
  CHECK(sd_neighbour_build(&nb, &p, &s, &got) == SLSDEM_ERR_INVALID);
  CHECK(strstr(nb.why, "periodic axis x") != NULL);
  sd_pairs_free(&got);
  sd_neighbour_free(&nb);
  sd_particles_free(&p);
}

static double value_of(int64_t lo, int64_t hi) { return (double)lo * 100000.0 + (double)hi; }

/* Pair field values follow the gid pair after the rows are permuted and moved. */
static void test_carry_over(void) {
  slsdem_scene s =
      box(0.4, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_WALL);
  sd_particles p;
  sd_particles_init(&p);
  size_t n = 2000;
  fill_random(&p, n, &s, 0.003, 0.0, 11);
  sd_neighbour nb;
  sd_neighbour_init(&nb, 0.004);
  sd_pairs pr;
  memset(&pr, 0, sizeof pr);
  char why[256];
  sd_field *f = sd_field_set_register(&pr.set, "test.value", SLSDEM_FIELD_REAL, 2, "1", 0, -1.0,
                                      "test", why, sizeof why);
  CHECK(f != NULL);
  CHECK(sd_neighbour_build(&nb, &p, &s, &pr) == 0);
  size_t n_old = pr.set.n;
  CHECK(n_old > 1000);
  f = sd_field_set_find(&pr.set, "test.value");
  for (size_t q = 0; q < pr.set.n; q++) {
    sd_field_real(f, 0)[q] = value_of(pr.gid_lo[q], pr.gid_hi[q]);
    sd_field_real(f, 1)[q] = -value_of(pr.gid_lo[q], pr.gid_hi[q]);
  }
  key *old = sorted_keys(&pr);

  /* permute the rows (reverse order, then a stride shuffle) and move them */
  size_t *perm = malloc(n * sizeof *perm);
  for (size_t k = 0; k < n; k++)
    perm[k] = (k * 7919) % n; /* 7919 is prime, coprime with 2000 */
  CHECK(sd_field_set_permute(&p.set, perm, n) == 0);
  CHECK(sd_neighbour_needs_rebuild(&nb, &p) == 1); /* the order changed */
  slsdem_rng g;
  slsdem_rng_init(&g, 5, 0, 0);
  double *x = pos(&p)->data[0], *y = pos(&p)->data[1], *z = pos(&p)->data[2];
  for (size_t i = 0; i < n; i++) {
    x[i] += 0.01 * (slsdem_rng_u01(&g) - 0.5);
    y[i] += 0.01 * (slsdem_rng_u01(&g) - 0.5);
    z[i] += 0.01 * (slsdem_rng_u01(&g) - 0.5);
  }
  CHECK(sd_neighbour_build(&nb, &p, &s, &pr) == 0);
  sd_pairs ref;
  memset(&ref, 0, sizeof ref);
  CHECK(sd_neighbour_brute_force(&p, &s, 0.004, &ref) == 0);
  check_same_pairs(&p, &pr, &ref, "after permutation and motion");
  f = sd_field_set_find(&pr.set, "test.value");
  size_t carried = 0, fresh = 0, wrong = 0;
  for (size_t q = 0; q < pr.set.n; q++) {
    key k = {pr.gid_lo[q], pr.gid_hi[q]};
    int was = bsearch(&k, old, n_old, sizeof *old, cmp_key) != NULL;
    double v0 = sd_field_real(f, 0)[q], v1 = sd_field_real(f, 1)[q];
    if (was) {
      carried++;
      if (v0 != value_of(k.lo, k.hi) || v1 != -value_of(k.lo, k.hi))
        wrong++;
    } else {
      fresh++;
      if (v0 != -1.0 || v1 != -1.0)
        wrong++;
    }
  }
  CHECK(wrong == 0);
  CHECK(carried > 100); /* both kinds really occur */
  CHECK(fresh > 100);
  free(old);
  free(perm);
  sd_pairs_free(&ref);
  sd_pairs_free(&pr);
  sd_neighbour_free(&nb);
  sd_particles_free(&p);
}

static void test_rebuild_criterion(void) {
  slsdem_scene s = box(1.0, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_WALL, SLSDEM_BOUNDARY_WALL);
  sd_particles p;
  sd_particles_init(&p);
  fill_random(&p, 50, &s, 0.004, 0.0, 21);
  double skin = 0.002;
  sd_neighbour nb;
  sd_neighbour_init(&nb, skin);
  sd_pairs pr;
  memset(&pr, 0, sizeof pr);
  CHECK(sd_neighbour_needs_rebuild(&nb, &p) == 1); /* never built */
  CHECK(sd_neighbour_build(&nb, &p, &s, &pr) == 0);
  CHECK(sd_neighbour_needs_rebuild(&nb, &p) == 0);
  double *x = pos(&p)->data[0], *y = pos(&p)->data[1];
  double *r = sd_particles_field(&p, "radius")->data[0];
  x[3] += 0.4 * skin;
  CHECK(sd_neighbour_needs_rebuild(&nb, &p) == 0);
  y[3] += 0.4 * skin; /* |d| = 0.566 skin > skin / 2 */
  CHECK(sd_neighbour_needs_rebuild(&nb, &p) == 1);
  y[3] -= 0.4 * skin;
  r[3] += 0.2 * skin; /* displacement 0.4 + growth 0.2 > 0.5 */
  CHECK(sd_neighbour_needs_rebuild(&nb, &p) == 1);
  r[3] -= 0.2 * skin;
  x[3] -= 0.4 * skin;
  /* a jump by one period is no displacement on a periodic axis */
  x[7] += s.hi[0] - s.lo[0];
  CHECK(sd_neighbour_needs_rebuild(&nb, &p) == 0);
  size_t first;
  sd_particles_append(&p, 1, &first);
  CHECK(sd_neighbour_needs_rebuild(&nb, &p) == 1);
  sd_pairs_free(&pr);
  sd_neighbour_free(&nb);
  sd_particles_free(&p);
}

/* Moves every row by its velocity times k (k = -1 undoes k = 1). */
static void drift(sd_particles *p, const double *vx, const double *vy, const double *vz, double k) {
  double *x = pos(p)->data[0], *y = pos(p)->data[1], *z = pos(p)->data[2];
  for (size_t i = 0; i < p->set.n; i++) {
    x[i] += k * vx[i];
    y[i] += k * vy[i];
    z[i] += k * vz[i];
  }
}

/* Pairs that overlap after the next drift but are not in the list now: the
 * contact would start with a pair the step cannot see coming (its approach is
 * unknown to the step control, and the overlap is a full step deep). */
static size_t unlisted_next_overlaps(sd_particles *p, const slsdem_scene *sc, const sd_pairs *list,
                                     const double *vx, const double *vy, const double *vz) {
  drift(p, vx, vy, vz, 1.0);
  sd_pairs touch;
  memset(&touch, 0, sizeof touch);
  CHECK(sd_neighbour_brute_force(p, sc, 0.0, &touch) == 0);
  drift(p, vx, vy, vz, -1.0);
  key *have = sorted_keys(list);
  size_t missing = 0;
  for (size_t q = 0; q < touch.set.n; q++) {
    key k = {touch.gid_lo[q], touch.gid_hi[q]};
    if (!bsearch(&k, have, list->set.n, sizeof *have, cmp_key))
      missing++;
  }
  free(have);
  sd_pairs_free(&touch);
  return missing;
}

/* A swarm, polydisperse 10:1, in a periodic box, every grain moving by
 * `step` per step in its own direction, the list checked before each step:
 * the pairs that overlapped unlisted (and the builds, when asked). */
static size_t swarm_missed(double skin, double step, int steps, int64_t *builds, int64_t *scanned,
                           int report) {
  const size_t n = 600;
  double *v = malloc(3 * n * sizeof *v);
  slsdem_rng g;
  slsdem_rng_init(&g, 8, 0, 0);
  for (size_t i = 0; i < n; i++) {
    double c = 2.0 * slsdem_rng_u01(&g) - 1.0, phi = 6.283185307179586 * slsdem_rng_u01(&g);
    double sn = sqrt(1.0 - c * c);
    v[i] = step * sn * cos(phi);
    v[n + i] = step * sn * sin(phi);
    v[2 * n + i] = step * c;
  }
  slsdem_scene sc =
      box(0.4, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC);
  sd_particles p;
  sd_particles_init(&p);
  fill_random(&p, n, &sc, 0.002, 0.0, 31);
  sd_neighbour nb;
  sd_neighbour_init(&nb, skin);
  sd_pairs pr;
  memset(&pr, 0, sizeof pr);
  size_t missed = 0;
  for (int k = 0; k < steps; k++) {
    if (sd_neighbour_needs_rebuild(&nb, &p))
      CHECK(sd_neighbour_build(&nb, &p, &sc, &pr) == 0);
    missed += unlisted_next_overlaps(&p, &sc, &pr, v, v + n, v + 2 * n);
    drift(&p, v, v + n, v + 2 * n, 1.0);
    if (report) /* every grain moved by step, to rounding */
      sd_neighbour_moved(&nb, step * (1.0 + 1e-12));
  }
  fprintf(stderr,
          "swarm at %.3g skin per step%s: %lld builds in %d steps, %lld rows scans, %zu pairs "
          "missed\n",
          step / skin, report ? " (bounds)" : "", (long long)nb.builds, steps,
          (long long)nb.checks_scanned, missed);
  if (builds)
    *builds = nb.builds;
  if (scanned)
    *scanned = nb.checks_scanned;
  free(v);
  sd_pairs_free(&pr);
  sd_neighbour_free(&nb);
  sd_particles_free(&p);
  return missed;
}

/* Two grains of radius r on the box's centre line along x, a gap apart. */
static void place_head_on(sd_particles *p, const slsdem_scene *sc, double r, double gap) {
  size_t first;
  sd_particles_append(p, 2, &first);
  for (int i = 0; i < 2; i++) {
    for (int a = 0; a < 3; a++)
      sd_field_real(pos(p), a)[first + i] = 0.5 * (sc->lo[a] + sc->hi[a]);
    sd_field_real(pos(p), 0)[first + i] += (i ? 1 : -1) * (r + 0.5 * gap);
    sd_field_real(sd_particles_field(p, "radius"), 0)[first + i] = r;
  }
}

/* Grains at constant speed, each step moving them skin/4: checked before
 * every step (as the clock does), the list must hold every pair that will
 * overlap after the step. skin/2 alone would let a pair close from just
 * outside the cutoff unlisted: two steps of skin/4 pass the check, the third
 * closes a head-on gap of skin by 3/2 skin. */
static void test_rebuild_one_step_early(void) {
  const double skin = 0.002, r = 0.005, s = 0.25 * skin;
  /* head-on: two grains from just outside the cutoff r_i + r_j + skin */
  {
    slsdem_scene sc =
        box(1.0, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_WALL, SLSDEM_BOUNDARY_WALL);
    sd_particles p;
    sd_particles_init(&p);
    place_head_on(&p, &sc, r, skin * (1.0 + 1e-3));
    const double *x = pos(&p)->data[0];
    double vx[2] = {s, -s}, vy[2] = {0, 0}, vz[2] = {0, 0};
    sd_neighbour nb;
    sd_neighbour_init(&nb, skin);
    sd_pairs pr;
    memset(&pr, 0, sizeof pr);
    int listed_before_contact = 0, missed = 0;
    for (int step = 0; step < 8; step++) {
      if (sd_neighbour_needs_rebuild(&nb, &p))
        CHECK(sd_neighbour_build(&nb, &p, &sc, &pr) == 0);
      double gap = x[1] - x[0] - 2 * r, gap_next = gap - 2 * s;
      if (gap >= 0.0 && gap_next < 0.0) /* the check before the gap closes */
        listed_before_contact = pr.set.n == 1;
      if (gap_next < 0.0 && pr.set.n != 1)
        missed++;
      drift(&p, vx, vy, vz, 1.0);
    }
    CHECK(listed_before_contact);
    CHECK(missed == 0);
    sd_pairs_free(&pr);
    sd_neighbour_free(&nb);
    sd_particles_free(&p);
  }
  /* a swarm at skin/4 per step; at 0.15 skin per step the list lasts
   * floor(skin / (2 x 0.15 skin)) = 3 steps: rebuilt early, not at every step */
  CHECK(swarm_missed(skin, 0.25 * skin, 40, NULL, NULL, 0) == 0);
  int64_t builds;
  CHECK(swarm_missed(skin, 0.15 * skin, 40, &builds, NULL, 0) == 0);
  CHECK(builds <= 1 + (40 + 2) / 3);
}

/* At steps much smaller than the skin the rebuild point is skin/2, as it
 * was: the early margin is one step's growth. With the movers' bounds
 * (report), the same, and the rows are read only in the last checks of each
 * list. */
static void tiny_steps(int report) {
  slsdem_scene sc = box(1.0, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_WALL, SLSDEM_BOUNDARY_WALL);
  sd_particles p;
  sd_particles_init(&p);
  fill_random(&p, 50, &sc, 0.004, 0.0, 23);
  const double skin = 0.002, ds = skin / 1000.0;
  double *x = pos(&p)->data[0];
  sd_neighbour nb;
  sd_neighbour_init(&nb, skin);
  sd_pairs pr;
  memset(&pr, 0, sizeof pr);
  CHECK(sd_neighbour_build(&nb, &p, &sc, &pr) == 0);
  double x_build = x[5];
  int rebuilds = 0, steps = 0;
  for (; steps < 2600 && rebuilds < 4; steps++) {
    x[5] += ds;
    if (report)
      sd_neighbour_moved(&nb, ds * (1.0 + 1e-9));
    if (sd_neighbour_needs_rebuild(&nb, &p)) {
      double d = x[5] - x_build;
      if (fabs(d - 0.5 * skin) > ds * (1.0 + 1e-6))
        fprintf(stderr, "rebuilt after %.6g skin (step %.3g skin)\n", d / skin, ds / skin);
      CHECK(fabs(d - 0.5 * skin) <= ds * (1.0 + 1e-6));
      CHECK(sd_neighbour_build(&nb, &p, &sc, &pr) == 0);
      x_build = x[5];
      rebuilds++;
    }
  }
  CHECK(rebuilds == 4);
  CHECK(nb.checks_skipped + nb.checks_scanned == steps);
  if (report)
    CHECK(nb.checks_scanned <= 4 * 3);
  else
    CHECK(nb.checks_skipped == 0);
  if (report) {
    /* a change without a bound: the next check reads the rows */
    CHECK(sd_neighbour_build(&nb, &p, &sc, &pr) == 0);
    int64_t scans = nb.checks_scanned;
    sd_neighbour_moved(&nb, 0.01 * skin);
    CHECK(sd_neighbour_needs_rebuild(&nb, &p) == 0 && nb.checks_scanned == scans);
    sd_neighbour_moved_unknown(&nb);
    x[9] += 0.6 * skin;
    CHECK(sd_neighbour_needs_rebuild(&nb, &p) == 1 && nb.checks_scanned == scans + 1);
    CHECK(sd_neighbour_build(&nb, &p, &sc, &pr) == 0);
    /* no bound since the build (a host that never reports): the rows are read */
    x[9] += 0.6 * skin;
    CHECK(sd_neighbour_needs_rebuild(&nb, &p) == 1);
    CHECK(sd_neighbour_build(&nb, &p, &sc, &pr) == 0);
    /* a bound that is no number counts as none */
    sd_neighbour_moved(&nb, NAN);
    x[9] += 0.6 * skin;
    CHECK(sd_neighbour_needs_rebuild(&nb, &p) == 1);
  }
  sd_pairs_free(&pr);
  sd_neighbour_free(&nb);
  sd_particles_free(&p);
}

/* With the hooks' bounds (sd_neighbour_moved) the rows are read only when
 * the bounds can no longer prove that none moved too far: the same builds,
 * no pair missed, and far fewer scans. */
static void test_rebuild_bounds(void) {
  const double skin = 0.002;
  for (int k = 0; k < 2; k++) {
    double step = k ? 0.15 * skin : 0.01 * skin;
    int64_t b_scan, b_bound, s_scan, s_bound;
    CHECK(swarm_missed(skin, step, 60, &b_scan, &s_scan, 0) == 0);
    CHECK(swarm_missed(skin, step, 60, &b_bound, &s_bound, 1) == 0);
    CHECK(b_bound == b_scan);
    /* without bounds every check but the first (nothing built) reads the rows */
    CHECK(s_scan == 59);
    if (k == 0)
      CHECK(s_bound <= 3 * b_bound);
    else
      CHECK(s_bound < s_scan);
  }
  tiny_steps(1);
}

int main(void) {
  test_random_sets();
  test_boundary_rows();
  test_too_small_box();
  test_carry_over();
  test_rebuild_criterion();
  test_rebuild_one_step_early();
  tiny_steps(0);
  test_rebuild_bounds();
  return sd_test_finish("unit_neighbour");
}
