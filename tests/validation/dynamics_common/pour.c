/* Pour-and-settle experiment (see pour.h). */
#include "pour.h"

#include <math.h>
#include <slsdem/random.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define PI 3.14159265358979323846

void pour_defaults(pour_setup *s) {
  memset(s, 0, sizeof *s);
  s->n = 1000;
  s->lateral = 8.0;
  s->radius = 0.5e-3;
  s->density = 1000.0;
  s->youngs = 2.0e6;
  s->poisson = 0.3;
  s->restitution = 0.1;
  s->friction = 0.0;
  s->start_fraction = 0.35;
  s->settle_energy = 1e-4;
  s->settle_force = 0.2;
  s->dt_fraction = 0.02;
  s->max_time = 1.0;
  s->seed = 1;
  s->rates = 0;
}

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Volume of a sphere (centre z, radius r) between the planes a < b. */
static double slab_volume(double z, double r, double a, double b) {
  double lo = fmax(a, z - r), hi = fmin(b, z + r);
  if (hi <= lo)
    return 0.0;
  /* integral of pi (r^2 - (h - z)^2) dh from lo to hi */
  double u0 = lo - z, u1 = hi - z;
  return PI * (r * r * (u1 - u0) - (u1 * u1 * u1 - u0 * u0 * u0) / 3.0);
}

int pour_and_settle(const pour_setup *s, pour_result *out) {
  memset(out, 0, sizeof *out);
  double r = s->radius, d = 2 * r, L = s->lateral * d;
  double vol = (double)s->n * 4.0 / 3.0 * PI * r * r * r;
  double h0 = vol / (L * L * s->start_fraction);
  double lo[3] = {0, 0, 0}, hi[3] = {L, L, h0 + 4 * d};
  slsdem_boundary b[3] = {SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_WALL};
  dem_world w;
  world_init(&w, lo, hi, b, -9.81, SD_DEM_HERTZ, s->friction > 0.0, 0, s->freeze_depth > 0.0);
  w.mat[0] = (sd_dem_material){s->density, s->youngs, s->poisson, s->restitution, s->friction, 0.0};
  if (world_prepare(&w) != 0)
    return -1;
  /* random sequential addition on a grid of cells of one diameter */
  int nx = (int)(L / d), nz = (int)(h0 / d) + 1;
  size_t ncell = (size_t)nx * nx * nz;
  int *head = malloc(ncell * sizeof *head), *next = malloc(s->n * sizeof *next);
  double *px = malloc(3 * s->n * sizeof *px);
  for (size_t c = 0; c < ncell; c++)
    head[c] = -1;
  slsdem_rng g;
  slsdem_rng_init(&g, s->seed, 0x706f7572, 0);
  size_t placed = 0;
  for (long tries = 0; placed < s->n && tries < 1000000000L; tries++) {
    double x = L * slsdem_rng_u01(&g), y = L * slsdem_rng_u01(&g);
    double z = r + (h0 - d) * slsdem_rng_u01(&g);
    int cx = (int)(x / L * nx), cy = (int)(y / L * nx), cz = (int)((z - r) / (h0 - d) * (nz - 1));
    int ok = 1;
    for (int oz = -1; oz <= 1 && ok; oz++)
      for (int oy = -1; oy <= 1 && ok; oy++)
        for (int ox = -1; ox <= 1 && ok; ox++) {
          int z2 = cz + oz;
          if (z2 < 0 || z2 >= nz)
            continue;
          int x2 = (cx + ox + nx) % nx, y2 = (cy + oy + nx) % nx;
          for (int q = head[((size_t)z2 * nx + y2) * nx + x2]; q >= 0; q = next[q]) {
            double dx = slsdem_min_image(px[3 * q] - x, L, 1);
            double dy = slsdem_min_image(px[3 * q + 1] - y, L, 1);
            double dz = px[3 * q + 2] - z;
            if (dx * dx + dy * dy + dz * dz < d * d)
              ok = 0;
          }
        }
    if (!ok)
      continue;
    px[3 * placed] = x;
    px[3 * placed + 1] = y;
    px[3 * placed + 2] = z;
    size_t c = ((size_t)cz * nx + cy) * nx + cx;
    next[placed] = head[c];
    head[c] = (int)placed;
    world_add(&w, x, y, z, r, 0);
    placed++;
  }
  free(head);
  free(next);
  free(px);
  /* step from the landing speed of the highest particle */
  double v_land = sqrt(2.0 * 9.81 * h0);
  sd_dem_arrays a;
  world_arrays(&w, &a);
  double dt = sd_dem_stable_dt(&w.model, &a, v_land, s->dt_fraction, 0.2);
  if (s->rates >= 2) {
    w.rates = s->rates;
    /* a pair's need is the one-rate step at the landing speed, slower ones longer */
    w.rate_fraction = dt / sd_dem_stable_dt(&w.model, &a, v_land, 1.0, INFINITY);
    dt *= s->rates;
  }
  double m = sd_dem_mass(&w.model, r, 0);
  double t = 0.0, t0 = now();
  long steps = 0;
  int settled = 0;
  size_t frozen = 0;
  while (t < s->max_time) {
    sd_dem_report rep;
    if (world_step(&w, dt, 0, &rep) != 0 || rep.nonfinite) {
      world_free(&w);
      return -1;
    }
    out->max_overlap_rel = fmax(out->max_overlap_rel, steps > 100 ? rep.max_overlap_rel : 0.0);
    t += dt;
    steps++;
    if (s->freeze_depth > 0.0 && steps % 1000 == 0) { /* after a step: forces are current */
      world_arrays(&w, &a);
      frozen = sd_dem_update_frozen(&w.model, &a, s->freeze_depth * d, 2 * d, 1e-3, 1.0);
    }
    /* static: kinetic energy per particle below settle_energy m g d and the
     * capped mean force ratio below settle_force */
    if (getenv("POUR_DEBUG") && steps % 5000 == 0)
      fprintf(stderr, "t=%.4f ke/mgd=%.3e ratio=%.4f vmax=%.3e\n", t,
              rep.kinetic / (double)w.p.set.n / (m * 9.81 * d), rep.force_ratio, rep.max_speed);
    if (steps % 200 == 0 && rep.kinetic / (double)w.p.set.n < s->settle_energy * m * 9.81 * d &&
        rep.force_ratio < s->settle_force && t > 0.02) {
      settled = 1;
      break;
    }
  }
  if (getenv("POUR_DEBUG")) {
    world_arrays(&w, &a);
    for (size_t i = 0; i < a.n; i++) {
      double f = sqrt(a.fx[i] * a.fx[i] + a.fy[i] * a.fy[i] + a.fz[i] * a.fz[i]) / (m * 9.81);
      double v = sqrt(a.vx[i] * a.vx[i] + a.vy[i] * a.vy[i] + a.vz[i] * a.vz[i]);
      if (f > 5.0 || v > 1e-3)
        fprintf(stderr,
                "row %zu: |F|/mg %.2f v %.3e z/d %.3f x/d %.3f y/d %.3f f=(%.2e %.2e %.2e)\n", i, f,
                v, a.z[i] / d, a.x[i] / d, a.y[i] / d, a.fx[i], a.fy[i], a.fz[i]);
    }
  }
  out->wall_seconds = now() - t0;
  out->time = t;
  out->steps = steps;
  out->settled = settled;
  out->frozen = frozen;
  /* surface: mean over columns of one diameter of the highest particle top */
  world_arrays(&w, &a);
  int nc = (int)s->lateral;
  double *top = calloc((size_t)nc * nc, sizeof *top);
  for (size_t i = 0; i < a.n; i++) {
    int cx = (int)(a.x[i] / L * nc), cy = (int)(a.y[i] / L * nc);
    cx = cx < 0 ? 0 : (cx >= nc ? nc - 1 : cx);
    cy = cy < 0 ? 0 : (cy >= nc ? nc - 1 : cy);
    top[cy * nc + cx] = fmax(top[cy * nc + cx], a.z[i] + r);
  }
  double surf = 0.0;
  for (int c = 0; c < nc * nc; c++)
    surf += top[c] / (nc * nc);
  free(top);
  double za = 3 * d, zb = surf - 3 * d, solid = 0.0;
  size_t nb = 0;
  for (size_t i = 0; i < a.n; i++) {
    solid += slab_volume(a.z[i], r, za, zb);
    nb += a.z[i] > za && a.z[i] < zb;
  }
  out->surface = surf;
  out->n_bulk = nb;
  out->phi_bulk = zb > za ? solid / (L * L * (zb - za)) : 0.0;
  world_free(&w);
  return 0;
}
