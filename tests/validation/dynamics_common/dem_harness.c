/* Stand-alone driver of the dynamics.dem kernel (see dem_harness.h). */
#include "dem_harness.h"

#include <math.h>
#include <slsdem/errors.h>
#include <slsdem/random.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

static void reg(sd_field_set *set, const char *name, slsdem_field_type t, int comps) {
  char why[256];
  if (!sd_field_set_register(set, name, t, comps, "", 0, 0.0, "dynamics.dem", why, sizeof why)) {
    fprintf(stderr, "register %s: %s\n", name, why);
    exit(2);
  }
}

void world_init(dem_world *w, const double lo[3], const double hi[3], const slsdem_boundary b[3],
                double gz, sd_dem_law law, int tangential, int rolling, int freeze) {
  memset(w, 0, sizeof *w);
  sd_particles_init(&w->p);
  reg(&w->p.set, "velocity", SLSDEM_FIELD_REAL, 3);
  reg(&w->p.set, "force", SLSDEM_FIELD_REAL, 3);
  if (tangential || rolling) {
    reg(&w->p.set, "angular_velocity", SLSDEM_FIELD_REAL, 3);
    reg(&w->p.set, "torque", SLSDEM_FIELD_REAL, 3);
  }
  if (freeze)
    reg(&w->p.set, "dynamics.dem.frozen", SLSDEM_FIELD_INT32, 1);
  if (tangential)
    reg(&w->pairs.set, "dynamics.dem.tangential_spring", SLSDEM_FIELD_REAL, 3);
  for (int a = 0; a < 3; a++) {
    w->scene.lo[a] = lo[a];
    w->scene.hi[a] = hi[a];
    w->scene.boundary[a] = b[a];
    w->model.lo[a] = lo[a];
    w->model.hi[a] = hi[a];
    w->model.length[a] = hi[a] - lo[a];
    w->model.periodic[a] = b[a] == SLSDEM_BOUNDARY_PERIODIC;
    w->model.wall[a] = b[a] == SLSDEM_BOUNDARY_WALL;
  }
  w->scene.gravity[2] = gz;
  w->model.gravity[2] = gz;
  w->model.law = law;
  w->model.clamp = 1;
  w->model.tangential = tangential;
  w->model.rolling = rolling;
  w->model.linear_k = 800.0;
  w->model.linear_c = 0.012;
  w->model.linear_kt_ratio = 2.0 / 7.0;
  w->model.n_materials = 1;
  const char *nt = getenv("DEM_THREADS");
  w->model.threads = nt ? atoi(nt) : 1;
  w->model.mat = w->mat;
  /* PA12 of the thesis (Table III-6.1) */
  w->mat[0] = (sd_dem_material){1030.0, 800e6, 0.38, 0.5, 0.0, 0.0};
  sd_neighbour_init(&w->nb, 0.0);
  w->coast_builds = -1;
}

int world_prepare(dem_world *w) {
  int rc = sd_dem_model_prepare(&w->model);
  if (rc)
    fprintf(stderr, "world_prepare: restitution not reachable\n");
  return rc;
}

size_t world_add(dem_world *w, double x, double y, double z, double r, int32_t mat) {
  size_t first;
  sd_particles_append(&w->p, 1, &first);
  double *pos[3] = {world_real(w, "position", 0), world_real(w, "position", 1),
                    world_real(w, "position", 2)};
  pos[0][first] = x;
  pos[1][first] = y;
  pos[2][first] = z;
  world_real(w, "radius", 0)[first] = r;
  ((int32_t *)sd_particles_field(&w->p, "material")->data[0])[first] = mat;
  /* skin: a tenth of the smallest radius */
  if (w->nb.skin == 0.0 || 0.1 * r < w->nb.skin)
    w->nb.skin = 0.1 * r;
  w->nb.builds = 0;
  w->coast_builds = -1;
  return first;
}

void colliding_bed(dem_world *w, int nx, int nz, double r, sd_dem_law law, int tangential,
                   uint64_t seed) {
  const double a = 1.995 * r;
  double lo[3] = {0, 0, 0}, hi[3] = {nx * a, nx * a, (nz + 8) * a};
  slsdem_boundary b[3] = {SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_WALL};
  world_init(w, lo, hi, b, -9.81, law, tangential, 0, 0);
  w->mat[0].friction = 0.5;
  world_prepare(w);
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < nx; j++)
      for (int i = 0; i < nx; i++)
        world_add(w, (i + 0.5) * a, (j + 0.5) * a, r * 1.001 + k * a, r, 0);
  double *v[3] = {world_real(w, "velocity", 0), world_real(w, "velocity", 1),
                  world_real(w, "velocity", 2)};
  for (size_t i = 0; i < w->p.set.n; i++) {
    slsdem_rng rng;
    slsdem_rng_init(&rng, seed, 0, i);
    for (int c = 0; c < 3; c++)
      v[c][i] = 0.05 * (2.0 * slsdem_rng_u01(&rng) - 1.0);
  }
}

double *world_real(dem_world *w, const char *name, int c) {
  sd_field *f = sd_particles_field(&w->p, name);
  return f ? (double *)f->data[c] : NULL;
}

void world_arrays(dem_world *w, sd_dem_arrays *a) {
  memset(a, 0, sizeof *a);
  a->n = w->p.set.n;
  a->x = world_real(w, "position", 0);
  a->y = world_real(w, "position", 1);
  a->z = world_real(w, "position", 2);
  a->vx = world_real(w, "velocity", 0);
  a->vy = world_real(w, "velocity", 1);
  a->vz = world_real(w, "velocity", 2);
  a->fx = world_real(w, "force", 0);
  a->fy = world_real(w, "force", 1);
  a->fz = world_real(w, "force", 2);
  if (w->model.tangential || w->model.rolling) {
    a->wx = world_real(w, "angular_velocity", 0);
    a->wy = world_real(w, "angular_velocity", 1);
    a->wz = world_real(w, "angular_velocity", 2);
    a->tx = world_real(w, "torque", 0);
    a->ty = world_real(w, "torque", 1);
    a->tz = world_real(w, "torque", 2);
  }
  a->r = world_real(w, "radius", 0);
  a->mat = sd_particles_field(&w->p, "material")->data[0];
  sd_field *fr = sd_particles_field(&w->p, "dynamics.dem.frozen");
  a->frozen = fr ? fr->data[0] : NULL;
  a->n_pairs = w->pairs.set.n;
  a->pairs = w->pairs.list;
  sd_field *h = sd_field_set_find(&w->pairs.set, "dynamics.dem.tangential_spring");
  if (h) {
    a->hx = h->data[0];
    a->hy = h->data[1];
    a->hz = h->data[2];
  }
}

int world_step(dem_world *w, double dt, int energies, sd_dem_report *rep) {
  int rc;
#ifdef _OPENMP
  /* the core's loops (the neighbour check) use as many threads as the kernel,
   * as the program sets them from run.threads */
  omp_set_num_threads(w->model.threads > 0 ? w->model.threads : 1);
#endif
  if (sd_neighbour_needs_rebuild(&w->nb, &w->p) &&
      (rc = sd_neighbour_build(&w->nb, &w->p, &w->scene, &w->pairs)) != 0) {
    fprintf(stderr, "neighbour build: %s\n", w->nb.why);
    return rc;
  }
  sd_dem_arrays a;
  world_arrays(w, &a);
  a.continues = w->continuous && !w->rows_changed;
  a.pairs_version = w->no_pairs_version ? 0 : (uint64_t)w->nb.builds;
  if (w->rows_changed || w->marks_version == 0)
    w->marks_version++;
  if (w->coast) {
    if (w->coast_cap < a.n) {
      w->coast_rows = realloc(w->coast_rows, a.n + 1);
      w->coast_cap = a.n;
    }
    if (w->coast_builds != w->nb.builds ||
        (w->coast_reach > 0.0 && w->coast_moved > w->coast_reach)) {
      sd_dem_mark_coasting(&w->model, &a, w->nb.skin, w->coast_reach, w->coast_rows);
      w->coast_builds = w->nb.builds;
      w->coast_moved = 0.0;
      w->marks_version++;
      a.continues = 0; /* rows that coasted have no packed row */
    }
    a.coast = w->coast_rows;
  }
  a.marks_version = w->no_marks_version ? 0 : w->marks_version;
  if (w->rates >= 2) {
    if (w->rate_cap < a.n) {
      int32_t *c = realloc(w->rate_classes, a.n * sizeof *c);
      if (!c)
        return SLSDEM_ERR_NOMEM;
      memset(c + w->rate_cap, 0, (a.n - w->rate_cap) * sizeof *c); /* new rows: coarse */
      w->rate_classes = c;
      for (int k = 0; k < 6; k++) {
        double *mm = realloc(w->rate_motion[k], a.n * sizeof *mm);
        if (!mm)
          return SLSDEM_ERR_NOMEM;
        w->rate_motion[k] = mm;
      }
      w->rate_cap = a.n;
    }
    double rmin[4];
    sd_dem_min_radii(&w->model, &a, rmin);
    sd_dem_rates *r = &w->last_rates;
    r->substeps = w->rates;
    r->classes = w->rate_classes;
    for (int k = 0; k < 6; k++)
      r->mean_motion[k] = w->rate_motion[k];
    sd_dem_rate_thresholds(&w->model, rmin, w->rate_fraction, INFINITY, dt, r);
    if ((rc = sd_dem_step_rates(&w->model, &a, &w->scratch, dt, r, energies, rep)) != 0)
      return rc;
    w->fine_row_steps += (long long)r->n_fine;
  } else if ((rc = sd_dem_step(&w->model, &a, &w->scratch, dt, energies, rep)) != 0)
    return rc;
  w->coasting_steps += (long long)rep->n_coasting;
  w->coast_moved += dt * rep->max_drift_speed;
  if (w->report_moves)
    sd_neighbour_moved(&w->nb, sd_dem_moved_bound(&w->model, dt, rep));
  w->coast_breaks += (long long)rep->coast_breaks;
  if (rep->coast_breaks)
    w->coast_builds = -1; /* classify anew */
  w->rows_changed = 0;
  w->steps++;
  int64_t *rows = malloc((a.n + 1) * sizeof *rows);
  size_t k = sd_dem_outside_open(&w->model, &a, rows);
  if (k > 0) {
    sd_neighbour_moved_unknown(&w->nb);
    unsigned char *rm = calloc(a.n, 1);
    for (size_t q = 0; q < k; q++)
      rm[rows[q]] = 1;
    sd_particles_compact(&w->p, rm);
    free(rm);
    w->removed += (int64_t)k;
    w->rows_changed = 1;
  }
  free(rows);
  return 0;
}

void world_free(dem_world *w) {
  sd_particles_free(&w->p);
  sd_pairs_free(&w->pairs);
  sd_neighbour_free(&w->nb);
  sd_dem_model_free(&w->model);
  sd_dem_scratch_free(&w->scratch);
  free(w->coast_rows);
  free(w->rate_classes);
  for (int k = 0; k < 6; k++)
    free(w->rate_motion[k]);
}

void cloud_box(int nx, int nz, double r, double lo[3], double hi[3]) {
  const double a = 2.6 * r;
  lo[0] = lo[1] = lo[2] = 0.0;
  hi[0] = hi[1] = nx * a;
  hi[2] = (nz + 2) * a;
}

void cloud_fill(dem_world *w, int nx, int nz, double r, int scene) {
  const double a = 2.6 * r, jitter = 0.25 * r; /* jitter < (a - 2 r) / 2: no overlaps */
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < nx; j++)
      for (int i = 0; i < nx; i++) {
        slsdem_rng rng;
        slsdem_rng_init(&rng, 11, 0, (uint64_t)((k * nx + j) * nx + i));
        double d[3];
        for (int c = 0; c < 3; c++)
          d[c] = jitter * (2.0 * slsdem_rng_u01(&rng) - 1.0);
        world_add(w, (i + 0.5) * a + d[0], (j + 0.5) * a + d[1], r * 1.02 + k * a + jitter + d[2],
                  r, 0);
      }
  size_t n = w->p.set.n;
  double *v[3] = {world_real(w, "velocity", 0), world_real(w, "velocity", 1),
                  world_real(w, "velocity", 2)};
  for (size_t i = 0; i < n; i++) {
    slsdem_rng rng;
    slsdem_rng_init(&rng, 12, 0, i);
    for (int c = 0; c < 3; c++)
      v[c][i] =
          scene == CLOUD_POUR ? (c == 2 ? -0.5 : 0.0) : 1.0 * (2.0 * slsdem_rng_u01(&rng) - 1.0);
  }
}

void gas_fill(dem_world *w, double r, int side, double a, int hot_every, double hot, double cold,
              double *vmax_out) {
  slsdem_rng g;
  slsdem_rng_init(&g, 42, 1, 0);
  double gap = a - 2 * r;
  for (int i = 0; i < side; i++)
    for (int j = 0; j < side; j++)
      for (int k = 0; k < side; k++)
        world_add(w, (i + 0.5) * a + 0.4 * gap * (slsdem_rng_u01(&g) - 0.5),
                  (j + 0.5) * a + 0.4 * gap * (slsdem_rng_u01(&g) - 0.5),
                  (k + 0.5) * a + 0.4 * gap * (slsdem_rng_u01(&g) - 0.5), r, 0);
  size_t n = w->p.set.n;
  double *v[3] = {world_real(w, "velocity", 0), world_real(w, "velocity", 1),
                  world_real(w, "velocity", 2)};
  double mean[3] = {0, 0, 0}, vmax = 0.0;
  for (size_t i = 0; i < n; i++) {
    double scale = hot_every > 0 && i % (size_t)hot_every == 0 ? hot : cold;
    for (int c = 0; c < 3; c++) {
      v[c][i] = scale * (slsdem_rng_u01(&g) - 0.5);
      mean[c] += v[c][i] / (double)n;
    }
  }
  for (size_t i = 0; i < n; i++) {
    double s2 = 0;
    for (int c = 0; c < 3; c++) {
      v[c][i] -= mean[c]; /* no net momentum */
      s2 += v[c][i] * v[c][i];
    }
    vmax = fmax(vmax, sqrt(s2));
  }
  *vmax_out = vmax;
}
