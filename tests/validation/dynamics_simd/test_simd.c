/* The contact kernel gives the same bits with every vector instruction set
 * it is built for (sd_dem_model.simd: baseline, AVX2, AVX-512; the module
 * parameter simd): each lane computes one contact with the same operations
 * in the same order, and no floating-point contraction is allowed (C11).
 * A disordered, colliding bed of 4608 grains, run 300 steps, with friction
 * and tangential history (the kernel with spins and springs) and without
 * (the kernel without either), with tensile forces clamped and not. The
 * instruction sets this CPU lacks are reported and left out: at least the
 * baseline and the widest this CPU has are compared. With AVX-512 the pair
 * loop goes eight listed pairs at a time (hertz_pairs8) and the finishing
 * pass eight rows at a time (finish8_avx512): the bed is also run with
 * mixed radii and mixed materials (the pair constants lane by lane), and a granular gas over a
 * floor has grains in free flight and frozen grains (the pairs to skip
 * read as bits made once per list and marks, and pair by pair). Compared: every
 * step's report (energies, extremes, counts, what the step proposal reads),
 * then the state and the tangential springs. And the same on two threads
 * that own their rows (the eight-pair loop over each thread's list, with
 * the partners it shares read from their ghosts); there the pair counts of
 * the threads' next split are also checked. And a cloud falling on a bed of
 * 8784 grains on two threads that own their rows, with grains in free
 * flight and frozen grains (the owner lists' skips as bits and their
 * blocks' counts made once per lists and marks, and pair by pair). */
#include "../dynamics_common/dem_harness.h"
#include "sd_test.h"
#include <slsdem/random.h>
#include <string.h>

static const char *simd_names[] = {"auto", "baseline", "avx2", "avx512"};

/* What a run is compared by: values appended in order, compared bit for bit. */
typedef struct trace {
  double *v;
  size_t n, cap;
} trace;

static void trace_add(trace *t, double x) {
  if (t->n == t->cap) {
    size_t cap = t->cap ? 2 * t->cap : 4096;
    double *v = realloc(t->v, cap * sizeof *v);
    if (!v) {
      CHECK(!"out of memory");
      return;
    }
    t->v = v;
    t->cap = cap;
  }
  t->v[t->n++] = x;
}

/* Every value of a step's report: energies, extremes, counts and what the
 * step proposal reads (the pair loop's stats). */
static void trace_report(trace *t, const sd_dem_report *r) {
  const double v[] = {r->kinetic,
                      r->elastic,
                      r->gravity_pe,
                      r->max_speed,
                      r->max_drift_speed,
                      r->max_overlap_rel,
                      (double)r->n_moving,
                      r->force_ratio,
                      (double)r->nonfinite,
                      r->contact_speed,
                      r->approach_speed,
                      r->approach_time,
                      (double)r->contacts,
                      (double)r->n_coasting,
                      (double)r->coast_breaks};
  for (size_t k = 0; k < sizeof v / sizeof v[0]; k++)
    trace_add(t, v[k]);
}

/* The world's position, velocity, spin and force (zero spins without
 * friction), the rows prepared for the next step, and the tangential
 * springs of its listed pairs. */
static void trace_state(trace *t, dem_world *w) {
  size_t n = w->p.set.n;
  const char *names[] = {"position", "velocity", "angular_velocity", "force"};
  for (int f = 0; f < 4; f++)
    for (int c = 0; c < 3; c++) {
      const double *src = world_real(w, names[f], c);
      for (size_t i = 0; i < n; i++)
        trace_add(t, src ? src[i] : 0.0);
    }
  sd_dem_arrays arr;
  world_arrays(w, &arr);
  /* the rows the last step prepared for the next (packed row and force
   * accumulators; none for a row in free flight), when it prepared them */
  if (w->scratch.prepared && w->scratch.prepared_n == n)
    for (size_t i = 0; i < n; i++) {
      if (w->coast && w->coast_rows && w->coast_rows[i])
        continue;
      for (int c = 0; c < SD_DEM_ROW_DOUBLES; c++)
        trace_add(t, w->scratch.vp[SD_DEM_ROW_DOUBLES * i + (size_t)c]);
      for (int c = 0; c < 6; c++)
        trace_add(t, w->scratch.fk[SD_DEM_FORCE_DOUBLES * i + (size_t)c]);
    }
  if (arr.hx)
    for (size_t q = 0; q < arr.n_pairs; q++) {
      trace_add(t, arr.hx[q]);
      trace_add(t, arr.hy[q]);
      trace_add(t, arr.hz[q]);
    }
}

/* Values of b that differ from a's in their bits (all of b's if the lengths differ). */
static size_t trace_differ(const trace *a, const trace *b) {
  if (a->n != b->n)
    return b->n > a->n ? b->n : a->n;
  size_t differ = 0;
  for (size_t k = 0; k < a->n; k++)
    differ += memcmp(&a->v[k], &b->v[k], sizeof(double)) != 0;
  return differ;
}

/* Mixed radii: a third of the grains, drawn at random, of 1.002 times the
 * radius (slightly larger, so that they still touch their neighbours), so
 * that pairs of three kinds follow each other in the list. */
static void mix_radii(dem_world *w, uint64_t seed) {
  double *radius = world_real(w, "radius", 0);
  for (size_t i = 0; i < w->p.set.n; i++) {
    slsdem_rng rng;
    slsdem_rng_init(&rng, seed, 0, i);
    if (slsdem_rng_u01(&rng) < 1.0 / 3.0)
      radius[i] *= 1.002;
  }
}

/* Mixed materials: a third of the grains, drawn at random, of a second
 * material, stiffer and denser than the first, so that pairs of three
 * kinds of constants follow each other in the list (the lanes take the
 * materials from the field, not from the packed rows). */
static void mix_materials(dem_world *w, uint64_t seed) {
  w->mat[1] = w->mat[0];
  w->mat[1].youngs *= 1.5;
  w->mat[1].density *= 1.2;
  w->model.n_materials = 2;
  CHECK(world_prepare(w) == 0);
  int32_t *mat = sd_particles_field(&w->p, "material")->data[0];
  for (size_t i = 0; i < w->p.set.n; i++) {
    slsdem_rng rng;
    slsdem_rng_init(&rng, seed, 0, i);
    mat[i] = slsdem_rng_u01(&rng) < 1.0 / 3.0 ? 1 : 0;
  }
}

/* 300 steps of the colliding bed w at its stable step: every step's report
 * into t, then the state; the contact-steps summed. */
static long long run_steps(dem_world *w, int energies, trace *t) {
  sd_dem_arrays arr;
  world_arrays(w, &arr);
  double dt = sd_dem_stable_dt(&w->model, &arr, 1.0, 0.01, 0.2);
  sd_dem_report rep;
  memset(&rep, 0, sizeof rep);
  long long contacts = 0;
  for (int s = 0; s < 300; s++) {
    if (world_step(w, dt, energies, &rep) != 0) {
      CHECK(!"a step failed");
      break;
    }
    trace_report(t, &rep);
    contacts += rep.contacts;
  }
  trace_state(t, w);
  return contacts;
}

/* The colliding bed (mixed 1: mix_radii, 2: mix_materials): every step's
 * report, then the state after 300 steps. */
static trace run(int simd, int tangential, int clamp, int mixed, long long *contacts) {
  dem_world w;
  colliding_bed(&w, 24, 8, 25e-6, SD_DEM_HERTZ, tangential, 11);
  if (mixed == 1)
    mix_radii(&w, 12);
  if (mixed == 2)
    mix_materials(&w, 13);
  w.model.simd = simd;
  w.model.clamp = clamp;
  trace t = {NULL, 0, 0};
  *contacts = run_steps(&w, 1, &t);
  world_free(&w);
  return t;
}

/* A granular gas landing on the floor, the finishing pass's other rows: grains in
 * free flight (marks after each rebuild), frozen grains (every 100 steps,
 * those that touch something and move slower than 1 m/s, whatever their
 * depth) and the energies taken at every step. Every step's report, the
 * state after 600 steps and the frozen count; the row-steps in free flight
 * and the frozen count also apart. */
static trace run_landing(int simd, int marks_versioned, int big, int threads, long long *coasting,
                         size_t *frozen, int *bit_steps) {
  const double r = 25e-6;
  const int nx = 12, nz = 10, energies = !big;
  dem_world w;
  if (big) {
    /* 8784 grains, no energies: two threads own their rows (from 8193
     * grains and pairs on, in steps without energies). A bed as
     * colliding_bed's, 24 x 24 x 13, and 18 x 18 x 4 grains at rest on a
     * looser lattice above it, which fly free until they near it */
    const double a = 1.995 * r, c = 2.6 * r, top = r * 1.001 + 12 * a + r;
    double lo[3] = {0, 0, 0}, hi[3] = {24 * a, 24 * a, 21 * a};
    slsdem_boundary b[3] = {SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC,
                            SLSDEM_BOUNDARY_WALL};
    world_init(&w, lo, hi, b, -9.81, SD_DEM_HERTZ, 1, 0, 1);
    w.mat[0].friction = 0.5;
    world_prepare(&w);
    for (int k = 0; k < 13; k++)
      for (int j = 0; j < 24; j++)
        for (int i = 0; i < 24; i++)
          world_add(&w, (i + 0.5) * a, (j + 0.5) * a, r * 1.001 + k * a, r, 0);
    double *v[3] = {world_real(&w, "velocity", 0), world_real(&w, "velocity", 1),
                    world_real(&w, "velocity", 2)};
    for (size_t i = 0; i < w.p.set.n; i++) {
      slsdem_rng rng;
      slsdem_rng_init(&rng, 7, 0, i);
      for (int d = 0; d < 3; d++)
        v[d][i] = 0.05 * (2.0 * slsdem_rng_u01(&rng) - 1.0);
    }
    for (int k = 0; k < 4; k++)
      for (int j = 0; j < 18; j++)
        for (int i = 0; i < 18; i++)
          world_add(&w, (i + 0.5) * c, (j + 0.5) * c, top + 1.6 * r + k * c, r, 0);
  } else {
    double lo[3], hi[3];
    cloud_box(nx, nz, r, lo, hi);
    slsdem_boundary b[3] = {SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC,
                            SLSDEM_BOUNDARY_WALL};
    world_init(&w, lo, hi, b, -9.81, SD_DEM_HERTZ, 1, 0, 1);
    w.mat[0].friction = 0.5;
    world_prepare(&w);
  }
  w.model.simd = simd;
  w.continuous = 1;
  w.coast = 1;
  w.no_marks_version = !marks_versioned;
  w.model.threads = threads;
  if (!big)
    cloud_fill(&w, nx, nz, r, CLOUD_GAS);
  sd_dem_arrays arr;
  world_arrays(&w, &arr);
  double dt = sd_dem_stable_dt(&w.model, &arr, 1.0, 0.02, 0.2);
  sd_dem_report rep;
  memset(&rep, 0, sizeof rep);
  trace t = {NULL, 0, 0};
  *frozen = 0;
  *bit_steps = 0;
  const sd_dem_owned *o = &w.scratch.owned;
  for (int s = 0; s < 600; s++) {
    if (world_step(&w, dt, energies, &rep) != 0) {
      CHECK(!"a step failed");
      break;
    }
    trace_report(&t, &rep);
    /* an owner lists' step with the skips as bits: its blocks' counts are
     * those of the lists and the marks, 1 per entry read, 1/4 per skip */
    if (threads > 1 && o->skip_made != 0 && o->skip_made == o->made) {
      world_arrays(&w, &arr);
      const size_t n_blocks = o->bounds[o->threads];
      double *count = calloc(n_blocks, sizeof *count);
      for (size_t e = 0; count && e < o->start[o->threads]; e++) {
        size_t q = (size_t)(o->entries[e] >> 2), i = (size_t)arr.pairs[q].i,
               j = (size_t)arr.pairs[q].j;
        int skip = (arr.coast && (arr.coast[i] | arr.coast[j])) ||
                   (arr.frozen && arr.frozen[i] && arr.frozen[j]);
        count[((o->entries[e] & 1u) ? i : j) >> SD_DEM_OWNER_SHIFT] += skip ? 0.25 : 1.0;
      }
      size_t wrong = 0;
      for (size_t c = 0; count && c < n_blocks; c++)
        wrong += count[c] != o->block_step_cost[c];
      CHECK(count && wrong == 0);
      free(count);
      ++*bit_steps;
    }
    if (s % 100 == 99) {
      world_arrays(&w, &arr);
      *frozen = sd_dem_update_frozen(&w.model, &arr, -2 * r, 4 * r, big ? 0.03 : 1.0, 1e6);
      trace_add(&t, (double)*frozen);
      w.rows_changed = 1; /* the kernel prepares its rows anew */
    }
  }
  trace_state(&t, &w);
  *coasting = w.coasting_steps;
  world_free(&w);
  return t;
}

/* The colliding bed of 9216 grains (mixed: as in run) on two threads that own
 * their rows (sd_dem_owned), the rows reused (so the shared partners are read
 * from their ghosts), no energies (a step that takes them is not threaded):
 * every step's report, the state and springs after 300 steps; and the last
 * step's pair counts per owner block (the threads' next split) checked. */
static trace run_owned(int simd, int mixed, int ghosts, unsigned long long *ghost_steps) {
  dem_world w;
  colliding_bed(&w, 24, 16, 25e-6, SD_DEM_HERTZ, 1, 7);
  if (mixed)
    mix_radii(&w, 13);
  w.model.simd = simd;
  w.model.threads = 2;
  w.model.ghosts = ghosts;
  w.continuous = 1;
  trace t = {NULL, 0, 0};
  (void)run_steps(&w, 0, &t);
  sd_dem_arrays arr;
  world_arrays(&w, &arr);
  const sd_dem_owned *o = &w.scratch.owned;
  CHECK(o->version != 0 && o->threads == 2); /* the threads owned their rows */
  /* the last step's count per owner block, against the one made from the
   * threads' lists: each entry counts for the block of its own row (no pair
   * is skipped in this bed). Not compared between runs: which pairs two
   * threads share follows the split, made from measured times. */
  const size_t n_blocks = o->bounds ? o->bounds[o->threads] : 0;
  CHECK(n_blocks > 0 && !arr.coast && !arr.frozen);
  double *count = calloc(n_blocks ? n_blocks : 1, sizeof *count);
  for (size_t e = 0; count && e < o->start[o->threads]; e++) {
    size_t q = (size_t)(o->entries[e] >> 2);
    size_t row = (o->entries[e] & 1u) ? (size_t)arr.pairs[q].i : (size_t)arr.pairs[q].j;
    count[row >> SD_DEM_OWNER_SHIFT] += 1.0;
  }
  size_t wrong = 0;
  for (size_t c = 0; count && c < n_blocks; c++)
    wrong += count[c] != o->block_step_cost[c];
  CHECK(count && wrong == 0);
  free(count);
  *ghost_steps = (unsigned long long)o->ghost_steps;
  world_free(&w);
  return t;
}

static int compare_owned(void) {
  int compared = 0;
  trace with_ghosts = {NULL, 0, 0}; /* the monodisperse baseline with ghosts */
  /* with the ghosts (monodisperse and mixed radii), and without */
  for (int variant = 0; variant < 3; variant++) {
    const int mixed = variant == 1, ghosts = variant < 2;
    unsigned long long g0;
    trace base = run_owned(SD_DEM_SIMD_BASELINE, mixed, ghosts, &g0);
    for (int simd = SD_DEM_SIMD_AUTO; simd <= SD_DEM_SIMD_AVX512; simd++) {
      if (simd == SD_DEM_SIMD_BASELINE || !sd_dem_simd_supported(simd))
        continue;
      unsigned long long g;
      trace t = run_owned(simd, mixed, ghosts, &g);
      size_t differ = trace_differ(&base, &t);
      printf("two threads owning their rows, mixed %d, ghosts %d: %s against baseline: %zu of %zu "
             "values differ (ghosts read in %llu of 300 steps)\n",
             mixed, ghosts, simd_names[simd], differ, base.n, g);
      CHECK(differ == 0);
      CHECK(g == g0 && (ghosts ? g > 150 : g == 0));
      compared++;
      free(t.v);
    }
    if (variant == 2) { /* the ghosts change no bit */
      size_t differ = trace_differ(&with_ghosts, &base);
      printf("two threads owning their rows: without ghosts against with: %zu of %zu values "
             "differ\n",
             differ, base.n);
      CHECK(differ == 0);
    }
    if (variant == 0)
      with_ghosts = base;
    else
      free(base.v);
  }
  free(with_ghosts.v);
  return compared;
}

/* The landing scenes against one thread's scalar loop: the gas on a floor
 * on one thread, and the cloud falling on a bed on two threads that own
 * their rows; the skips read from bits made once per list and marks, and
 * from the marks pair by pair. */
static int compare_landing(void) {
  int compared = 0;
  for (int big = 0; big <= 1; big++) {
    size_t f0;
    long long c0;
    int bits;
    trace base = run_landing(SD_DEM_SIMD_BASELINE, 1, big, 1, &c0, &f0, &bits);
    CHECK(c0 > 0 && f0 > 0); /* the scene has both kinds of rows */
    for (int simd = SD_DEM_SIMD_AUTO; simd <= SD_DEM_SIMD_AVX512; simd++) {
      if (simd == SD_DEM_SIMD_BASELINE || !sd_dem_simd_supported(simd))
        continue;
      for (int versioned = 1; versioned >= 0; versioned--) {
        size_t f;
        long long c;
        trace t = run_landing(simd, versioned, big, big ? 2 : 1, &c, &f, &bits);
        CHECK(c == c0 && f == f0);
        if (big) /* the owner lists' bits only when the marks have versions */
          CHECK(versioned ? bits > 300 : bits == 0);
        size_t differ = trace_differ(&base, &t);
        printf("%s: %s, skips %s, against one thread's baseline: %zu of %zu values differ (%lld "
               "row-steps in free flight, %zu frozen, %d steps with the owner lists' skips as "
               "bits)\n",
               big ? "a cloud falling on a bed, 8784 grains, two threads owning their rows"
                   : "gas on a floor",
               simd_names[simd], versioned ? "as bits" : "pair by pair", differ, base.n, c, f,
               bits);
        CHECK(differ == 0);
        compared++;
        free(t.v);
      }
    }
    free(base.v);
  }
  return compared;
}

int main(void) {
  int compared = compare_landing() + compare_owned();
  /* the four kernels, and the mixed radii and materials with the widest */
  for (int variant = 0; variant < 6; variant++) {
    const int tangential = variant < 4 ? variant < 2 : 1,
              clamp = variant < 4 ? variant % 2 == 0 : 1, mixed = variant < 4 ? 0 : variant - 3;
    {
      long long c0;
      trace base = run(SD_DEM_SIMD_BASELINE, tangential, clamp, mixed, &c0);
      CHECK(c0 > 0);
      for (int simd = SD_DEM_SIMD_AUTO; simd <= SD_DEM_SIMD_AVX512; simd++) {
        if (simd == SD_DEM_SIMD_BASELINE)
          continue;
        if (!sd_dem_simd_supported(simd)) {
          printf("tangential %d, clamp %d, mixed %d: %s not on this CPU, left out\n", tangential,
                 clamp, mixed, simd_names[simd]);
          continue;
        }
        long long c;
        trace t = run(simd, tangential, clamp, mixed, &c);
        CHECK(c == c0);
        size_t differ = trace_differ(&base, &t);
        printf("tangential %d, clamp %d, mixed %d: %s against baseline: %zu of %zu values differ "
               "(%lld contact-steps)\n",
               tangential, clamp, mixed, simd_names[simd], differ, base.n, c);
        CHECK(differ == 0);
        compared++;
        free(t.v);
      }
      free(base.v);
    }
  }
  /* auto at least, on any CPU: once for the landing, six times for the bed */
  CHECK(compared >= 7);
  return sd_test_finish("validation_dynamics_simd");
}
