/* Hard cases of physics-notes 5 for the dynamics:
 *  1. particles inserted with 20 % overlap do not explode: every speed stays
 *     below the bound of energy conservation, sqrt(2 E_elastic(0) / m), the
 *     run continues and the cluster separates;
 *  2. 10:1 polydispersity: a mixture falls, lands and stays finite with
 *     overlaps small against the small radius;
 *  3. very soft (E = 1 MPa) and very stiff (E = 200 GPa) materials with the
 *     automatic step: a sphere resting on a wall reaches the Hertz static
 *     overlap (m g / (4/3 E* sqrt(R)))^(2/3) within 1 %, and a binary
 *     collision keeps its restitution within 0.002;
 *  4. particles leaving through an open side are removed and counted:
 *     remaining + removed = inserted;
 *  and the recoater blade and the freezing of the deep bed (physics-notes 4: deep grains that
 * cannot move need not be integrated). */
#include "../dynamics_common/dem_harness.h"
#include "sd_test.h"
#include <math.h>
#include <slsdem/random.h>
#include <string.h>

static const slsdem_boundary P = SLSDEM_BOUNDARY_PERIODIC, W = SLSDEM_BOUNDARY_WALL,
                             O = SLSDEM_BOUNDARY_OPEN;

/* The module's step rule: impact speed 1 m/s, twice the fastest particle, or
 * the speed the current overlaps would give, whichever is largest. */
static double auto_dt(dem_world *w, double vmax) {
  sd_dem_arrays a;
  world_arrays(w, &a);
  double v = fmax(1.0, 2.0 * vmax);
  v = fmax(v, sd_dem_overlap_speed(&w->model, &a, sd_dem_max_overlap(&w->model, &a)));
  return sd_dem_stable_dt(&w->model, &a, v, 0.01, 0.2);
}

static void overlap_20(void) {
  const double r = 25e-6, s = 1.6 * r; /* lattice spacing: 20 % of a diameter overlap */
  double lo[3] = {-20 * r, -20 * r, -20 * r}, hi[3] = {20 * r, 20 * r, 20 * r};
  slsdem_boundary b[3] = {W, W, W};
  dem_world w;
  world_init(&w, lo, hi, b, 0.0, SD_DEM_HERTZ, 1, 0, 0);
  w.mat[0].friction = 0.5;
  world_prepare(&w);
  for (int i = -1; i <= 1; i++)
    for (int j = -1; j <= 1; j++)
      for (int k = -1; k <= 1; k++)
        world_add(&w, i * s, j * s, k * s, r, 0);
  sd_dem_report rep;
  double dt = auto_dt(&w, 0.0);
  CHECK(world_step(&w, dt, 1, &rep) == 0);
  double e0 = rep.elastic, m = sd_dem_mass(&w.model, r, 0);
  double bound = sqrt(2.0 * e0 / m);
  double vmax = 0.0, t = dt;
  int finite = 1;
  long steps = 1;
  for (; t < 2e-5 && steps < 200000; steps++) {
    if (steps % 20 == 0)
      dt = auto_dt(&w, rep.max_speed);
    if (world_step(&w, dt, 0, &rep) != 0 || rep.nonfinite) {
      finite = 0;
      break;
    }
    vmax = fmax(vmax, rep.max_speed);
    t += dt;
  }
  sd_dem_arrays a;
  world_arrays(&w, &a);
  double ov = sd_dem_max_overlap(&w.model, &a);
  printf("20%% overlap: E_el = %.3e J, speed bound %.2f m/s, fastest %.2f m/s, %ld steps, "
         "overlap left %.4f r\n",
         e0, bound, vmax, steps, ov);
  CHECK(finite);
  CHECK(vmax > 0.0 && vmax <= bound);
  CHECK(ov < 0.05); /* separated (walls hold them, inelastic) */
  world_free(&w);
}

static void polydisperse(void) {
  const double rs = 0.1e-3, rl = 1.0e-3; /* 10:1 */
  double lo[3] = {0, 0, 0}, hi[3] = {6e-3, 6e-3, 8e-3};
  slsdem_boundary b[3] = {P, P, W};
  dem_world w;
  world_init(&w, lo, hi, b, -9.81, SD_DEM_HERTZ, 1, 0, 0);
  w.mat[0] = (sd_dem_material){2500.0, 5e7, 0.3, 0.3, 0.3, 0.0};
  world_prepare(&w);
  slsdem_rng g;
  slsdem_rng_init(&g, 3, 0, 0);
  /* 4 large spheres on a layer, two layers of small ones in a loose lattice above */
  for (int k = 0; k < 4; k++)
    world_add(&w, 1.5e-3 + 3e-3 * (k % 2), 1.5e-3 + 3e-3 * (k / 2), 1.2e-3, rl, 0);
  for (int i = 0; i < 20; i++)
    for (int j = 0; j < 20; j++)
      for (int k = 0; k < 2; k++)
        world_add(&w, (i + 0.5) * 0.3e-3 + 0.05e-3 * slsdem_rng_u01(&g),
                  (j + 0.5) * 0.3e-3 + 0.05e-3 * slsdem_rng_u01(&g), 2.3e-3 + k * 0.3e-3, rs, 0);
  size_t n0 = w.p.set.n;
  sd_dem_report rep;
  memset(&rep, 0, sizeof rep);
  double dt = auto_dt(&w, 0.0), t = 0.0, worst = 0.0;
  int finite = 1;
  long steps = 0;
  for (; t < 0.012; steps++) {
    if (steps % 200 == 0)
      dt = auto_dt(&w, rep.max_speed);
    if (world_step(&w, dt, 0, &rep) != 0 || rep.nonfinite) {
      finite = 0;
      break;
    }
    worst = fmax(worst, rep.max_overlap_rel);
    t += dt;
  }
  sd_dem_arrays a;
  world_arrays(&w, &a);
  int inside = 1;
  for (size_t i = 0; i < a.n; i++)
    if (a.z[i] < 0.0 || a.z[i] > hi[2])
      inside = 0;
  printf("10:1 mixture: %zu particles, %ld steps to t = %.3f s, largest overlap %.4f of the "
         "smaller radius, fastest %.3f m/s, neighbour builds %lld\n",
         n0, steps, t, worst, rep.max_speed, (long long)w.nb.builds);
  CHECK(finite);
  CHECK(w.p.set.n == n0);
  CHECK(inside);
  CHECK(worst < 0.05);
  world_free(&w);
}

/* A sphere resting on the floor: Hertz static overlap, and a collision's
 * restitution, for material of modulus youngs. */
static void material_extreme(double youngs, double density, const char *name) {
  const double r = 25e-6;
  double lo[3] = {-10 * r, -10 * r, 0}, hi[3] = {10 * r, 10 * r, 20 * r};
  slsdem_boundary b[3] = {P, P, W};
  dem_world w;
  world_init(&w, lo, hi, b, -9.81, SD_DEM_HERTZ, 0, 0, 0);
  w.mat[0] = (sd_dem_material){density, youngs, 0.3, 0.3, 0.0, 0.0};
  world_prepare(&w);
  world_add(&w, 0, 0, r, r, 0);
  double m = sd_dem_mass(&w.model, r, 0);
  double ew = w.model.wall_coef[0].e_star;
  double delta_eq = pow(m * 9.81 / (4.0 / 3.0 * ew * sqrt(r)), 2.0 / 3.0);
  sd_dem_report rep;
  memset(&rep, 0, sizeof rep);
  double dt = auto_dt(&w, 0.0);
  /* damping time of the contact: a few hundred collision times */
  long steps = 0;
  for (; steps < 400000; steps++) {
    if (world_step(&w, dt, 0, &rep) != 0 || rep.nonfinite)
      break;
    if (steps > 20000 && rep.max_speed < 1e-9 * sqrt(9.81 * r))
      break;
  }
  double delta = r - world_real(&w, "position", 2)[0];
  printf("%s (E = %.0e Pa): dt = %.3e s, static overlap %.6e m (Hertz %.6e), %ld steps\n", name,
         youngs, dt, delta, delta_eq, steps);
  CHECK(rep.nonfinite == 0);
  CHECK_REL(delta, delta_eq, 0.01);
  world_free(&w);

  /* binary collision at 0.5 m/s with the automatic step */
  double lo2[3] = {-100 * r, -10 * r, -10 * r}, hi2[3] = {100 * r, 10 * r, 10 * r};
  slsdem_boundary b2[3] = {O, O, O};
  world_init(&w, lo2, hi2, b2, 0.0, SD_DEM_HERTZ, 0, 0, 0);
  w.mat[0] = (sd_dem_material){density, youngs, 0.3, 0.3, 0.0, 0.0};
  world_prepare(&w);
  world_add(&w, -1.001 * r, 0, 0, r, 0);
  world_add(&w, 1.001 * r, 0, 0, r, 0);
  double *vx = world_real(&w, "velocity", 0);
  vx[0] = 0.25;
  vx[1] = -0.25;
  dt = auto_dt(&w, 0.0);
  for (long s = 0; s < 200000; s++) {
    if (world_step(&w, dt, 0, &rep) != 0 || rep.nonfinite)
      break;
    double *x = world_real(&w, "position", 0);
    if (s > 10 && x[1] - x[0] > 2.01 * r)
      break;
  }
  vx = world_real(&w, "velocity", 0);
  double e = (vx[1] - vx[0]) / 0.5;
  printf("%s: restitution %.5f (target 0.3)\n", name, e);
  CHECK_NEAR(e, 0.3, 0.002);
  world_free(&w);
}

static void leaving(void) {
  const double r = 25e-6;
  double lo[3] = {0, 0, 0}, hi[3] = {20 * r, 20 * r, 20 * r};
  slsdem_boundary b[3] = {O, P, O}; /* open in x and z: a box without floor or sides */
  dem_world w;
  world_init(&w, lo, hi, b, -9.81, SD_DEM_HERTZ, 0, 0, 0);
  world_prepare(&w);
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++)
      world_add(&w, (i + 1) * 3 * r, (j + 0.5) * 3 * r, 10 * r, r, 0);
  size_t n0 = w.p.set.n;
  double *vx = world_real(&w, "velocity", 0), *vz = world_real(&w, "velocity", 2);
  for (size_t i = 0; i < n0; i++) {
    vx[i] = (i % 3 == 0) ? 1.0 : 0.0; /* a third fly out sideways */
    vz[i] = (i % 3 == 1) ? 1.0 : 0.0; /* a third upwards, the rest fall out the bottom */
  }
  sd_dem_report rep;
  double dt = auto_dt(&w, 1.0);
  for (long s = 0; s < 2000000 && w.p.set.n > 0; s++)
    if (world_step(&w, dt, 0, &rep) != 0)
      break;
  printf("leaving: inserted %zu, remaining %zu, removed and counted %lld\n", n0, w.p.set.n,
         (long long)w.removed);
  CHECK(w.p.set.n == 0);
  CHECK((size_t)w.removed + w.p.set.n == n0);
  world_free(&w);
}

/* Freezing of the deep bed: deep, slow and supported grains freeze; a grain
 * at rest in the air (net force = weight) does not; frozen grains do not move;
 * shaking the top of the bed does not thaw them. */
static void freezing(void) {
  const double r = 25e-6, d = 2 * r;
  double lo[3] = {0, 0, 0}, hi[3] = {8 * d, 8 * d, 40 * d};
  slsdem_boundary b[3] = {P, P, W};
  dem_world w;
  world_init(&w, lo, hi, b, -9.81, SD_DEM_HERTZ, 0, 0, 1);
  world_prepare(&w);
  for (int k = 0; k < 16; k++)
    for (int j = 0; j < 4; j++)
      for (int i = 0; i < 8; i++)
        world_add(&w, (i + 0.5) * d, (j + 0.5) * d, r + k * d, r, 0);
  /* a grain in the air above the other half of the box, far below the top */
  size_t air = world_add(&w, 4 * d, 6 * d, 2 * d, r, 0);
  world_add(&w, 4 * d, 6 * d, 30 * d, r, 0); /* in the air too: touches nothing */
  sd_dem_arrays a;
  sd_dem_report rep;
  CHECK(world_step(&w, 1e-9, 0, &rep) == 0); /* builds the pair list */
  world_arrays(&w, &a);
  double m = sd_dem_mass(&w.model, r, 0);
  for (size_t i = 0; i < a.n; i++)
    a.fz[i] = 0.0; /* the lattice: balanced */
  a.fz[air] = -m * 9.81;
  a.fz[air + 1] = -m * 9.81;
  size_t frozen = sd_dem_update_frozen(&w.model, &a, 4 * d, 2 * d, 1e-3, 1.0);
  size_t expect = 0, wrong = 0;
  for (size_t i = 0; i < air; i++) {
    int deep = a.z[i] + r < 16 * d - 4 * d - 1e-12;
    expect += (size_t)deep;
    /* rows of the column y in [2 d, 4 d) see only lattice columns (y < 2 d wraps onto
     * the column of the high grain) */
    if (a.y[i] >= 2 * d && a.y[i] < 4 * d && a.frozen[i] != deep)
      wrong++;
  }
  printf("freezing: %zu frozen (%zu deep lattice grains), grain in the air frozen: %d\n", frozen,
         expect, a.frozen[air]);
  CHECK(frozen >= expect);
  CHECK(wrong == 0);
  CHECK(a.frozen[air] == 0);
  /* a frozen grain does not move in a step */
  size_t q = 0;
  while (!a.frozen[q])
    q++;
  double z0 = a.z[q];
  CHECK(world_step(&w, 1e-9, 0, &rep) == 0);
  world_arrays(&w, &a);
  CHECK(a.z[q] == z0 && a.vz[q] == 0.0);
  CHECK(rep.n_moving == a.n - frozen);
  /* a layer lands: the top four lattice layers move fast and feel their
   * weight and more; they still touch the bed, so its surface stays where it
   * is and the deep bed stays frozen (a surface taken from resting grains only
   * dropped to the frozen ones and thawed the top four frozen layers) */
  for (size_t i = 0; i < air; i++)
    if (a.z[i] > 12 * d) {
      a.vz[i] = -0.05;
      a.fz[i] = -2.0 * m * 9.81;
    }
  size_t still = sd_dem_update_frozen(&w.model, &a, 4 * d, 2 * d, 1e-3, 1.0);
  printf("freezing: %zu of %zu stay frozen while the top of the bed is shaken\n", still, frozen);
  CHECK(still == frozen);
  world_free(&w);
}

/* Recoater blade: a rigid plate moving at v hits a grain at rest on a
 * frictionless floor; in the blade's frame the grain rebounds with the
 * restitution e, so it leaves at (1 + e) v. A grain below the lower edge
 * passes under untouched. */
static void blade(void) {
  const double r = 25e-6, vb = 0.5;
  double lo[3] = {0, 0, 0}, hi[3] = {200 * r, 10 * r, 20 * r};
  slsdem_boundary b[3] = {W, P, W};
  for (int under = 0; under <= 1; under++) {
    dem_world w;
    world_init(&w, lo, hi, b, -9.81, SD_DEM_HERTZ, 0, 0, 0);
    w.mat[0].restitution = 0.3;
    world_prepare(&w);
    double m = sd_dem_mass(&w.model, r, 0);
    double k = sd_dem_hertz_stiffness(w.model.wall_coef[0].e_star, r);
    double zeq = r - pow(m * 9.81 / k, 2.0 / 3.0); /* resting on the floor */
    world_add(&w, 20 * r, 5 * r, zeq, r, 0);
    w.model.blade = 1;
    w.model.blade_v = vb;
    w.model.blade_z = under ? 2.5 * r : 0.5 * r;
    double x0 = 18 * r, dt = auto_dt(&w, 0.0);
    sd_dem_report rep;
    for (long s = 0; s < 400000; s++) {
      w.model.blade_x = x0 + vb * s * dt;
      if (world_step(&w, dt, 0, &rep) != 0 || w.model.blade_x > 24 * r)
        break;
    }
    double vx = world_real(&w, "velocity", 0)[0];
    printf("blade (lower edge %.1f r): grain speed %.5f m/s, expected %.5f\n", w.model.blade_z / r,
           vx, under ? 0.0 : 1.3 * vb);
    if (under)
      CHECK(vx == 0.0);
    else
      CHECK_NEAR(vx, 1.3 * vb, 0.002 * vb);
    world_free(&w);
  }
}

int main(void) {
  blade();
  freezing();
  overlap_20();
  polydisperse();
  material_extreme(1e6, 1000.0, "very soft");
  material_extreme(2e11, 7800.0, "very stiff");
  leaving();
  return sd_test_finish("validation_dynamics_hard_cases");
}
