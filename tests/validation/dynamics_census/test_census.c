/* Step census (step_census.h): each moving grain's own step need, and the
 * grain-steps a block (multi-rate) scheme would take against one global step.
 * Small scenes whose needs follow by hand from the rule's bounds:
 *  - two grains closing on each other across a gap, eight at rest far away
 *    without gravity: the pair needs max(gap / (2 v), f t_c(v)) (or its travel
 *    bound), the grains at rest nothing (they sit on the top level);
 *  - the same two in contact: f t_c at the speed sqrt(v^2 + 2 E_n / m*) their
 *    energy stands for, and a global step of a third of it puts them on level 1;
 *  - a frozen partner is not counted and binds nobody;
 *  - a grain at rest under gravity needs sqrt(2 reach / g);
 *  - every grain bound by the global step: the gain is exactly 1.
 * The levels are powers of two, so the expected sums are exact up to rounding. */
#include "../../../modules/dynamics/dem/step_census.h"
#include "../dynamics_common/dem_harness.h"
#include "sd_test.h"

#include <math.h>
#include <string.h>

static const double R = 25e-6, FC = 0.05, DISPLACEMENT = 0.02;

typedef struct scene {
  dem_world w;
  sd_dem_arrays a;
  double rmin[1];
} scene;

/* Grains 0 and 1 on the x axis, centre distance dist, closing at v_rel;
 * grains 2..n-1 at rest on a far lattice. */
static void build(scene *s, size_t n, double dist, double v_rel, double gz, int freeze) {
  double lo[3] = {0, 0, 0}, hi[3] = {40 * R, 40 * R, 40 * R};
  slsdem_boundary b[3] = {SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC,
                          SLSDEM_BOUNDARY_PERIODIC};
  world_init(&s->w, lo, hi, b, gz, SD_DEM_HERTZ, 0, 0, freeze);
  world_prepare(&s->w);
  world_add(&s->w, 10 * R, 5 * R, 5 * R, R, 0);
  world_add(&s->w, 10 * R + dist, 5 * R, 5 * R, R, 0);
  for (size_t k = 2; k < n; k++)
    world_add(&s->w, 5 * R + 8 * R * (double)(k % 4), 20 * R + 8 * R * (double)(k / 4), 25 * R, R,
              0);
  double *vx = world_real(&s->w, "velocity", 0);
  vx[0] = 0.5 * v_rel;
  vx[1] = -0.5 * v_rel;
  if (sd_neighbour_build(&s->w.nb, &s->w.p, &s->w.scene, &s->w.pairs) != 0) {
    fprintf(stderr, "neighbour build failed\n");
    exit(2);
  }
  world_arrays(&s->w, &s->a);
  sd_dem_min_radii(&s->w.model, &s->a, s->rmin);
}

/* f t_c(v) of the rule: the smaller of the pair's and the wall's collision
 * times of the smallest grains (sd_dem_stable_dt_for), from contact.h alone. */
static double collision_need(const sd_dem_model *m, double v) {
  double mass = m->mat[0].density * 4.0 / 3.0 * M_PI * R * R * R;
  double kp = sd_dem_hertz_stiffness(m->coef[0].e_star, 0.5 * R);
  double kw = sd_dem_hertz_stiffness(m->wall_coef[0].e_star, R);
  return FC *
         fmin(sd_dem_hertz_contact_time(0.5 * mass, kp, v), sd_dem_hertz_contact_time(mass, kw, v));
}

/* sqrt(vn^2 + 2 E_n / m*) of two grains of radius R with overlap delta. */
static double energy_speed(const sd_dem_model *m, double vn, double delta) {
  double mass = m->mat[0].density * 4.0 / 3.0 * M_PI * R * R * R;
  double energy =
      0.4 * sd_dem_hertz_stiffness(m->coef[0].e_star, 0.5 * R) * delta * delta * sqrt(delta);
  return sqrt(vn * vn + 2.0 * energy / (0.5 * mass));
}

static sd_dem_census census(scene *s, double dt) {
  sd_dem_census c;
  memset(&c, 0, sizeof c);
  CHECK(sd_dem_step_census(&s->w.model, &s->a, s->rmin, FC, INFINITY, DISPLACEMENT * R, dt, &c) ==
        0);
  return c;
}

int main(void) {
  const double reach = DISPLACEMENT * R, top = ldexp(1.0, -SD_DEM_CENSUS_LEVELS);
  {
    /* closing across a gap of 0.05 R (within the skin of 0.1 R: listed) */
    scene s;
    const double v = 0.4, gap = 0.05 * R;
    build(&s, 10, 2 * R + gap, v, 0.0, 0);
    double need = fmin(fmax(0.5 * gap / v, collision_need(&s.w.model, v)), reach / (0.5 * v));
    sd_dem_census c = census(&s, need);
    CHECK_NEAR(c.moving, 10.0, 0.0);
    CHECK_REL(c.blocks, 2.0 + 8.0 * top, 1e-12);
    CHECK_REL(c.ideal, 2.0, 1e-12);
    CHECK_NEAR(c.level0, 2.0, 0.0);
    CHECK_NEAR(c.by_closing, 2.0, 0.0);
    CHECK_NEAR(c.unbound, 8.0, 0.0);
    CHECK_NEAR(c.by_contact + c.by_travel + c.by_fall, 0.0, 0.0);
    CHECK_NEAR(c.moving_full, 10.0, 0.0); /* no free-flight marks */
    CHECK_REL(c.blocks_full, c.blocks, 1e-15);
    /* the grains at rest marked as in free flight: only the pair pays full */
    uint8_t marks[10] = {0, 0, 1, 1, 1, 1, 1, 1, 1, 1};
    s.a.coast = marks;
    c = census(&s, need);
    CHECK_NEAR(c.moving_full, 2.0, 0.0);
    CHECK_REL(c.blocks_full, 2.0, 1e-12);
    s.a.coast = NULL;
    /* a global step a bit shorter than the need: the pair moves up no level */
    c = census(&s, 0.6 * need);
    CHECK_REL(c.blocks, 2.0 + 8.0 * top, 1e-12);
    CHECK_REL(c.ideal, 2.0 * 0.6, 1e-12);
    world_free(&s.w);
  }
  {
    /* in contact: overlap 1e-3 R, closing at 0.1 m/s */
    scene s;
    const double v = 0.1, delta = 1e-3 * R;
    build(&s, 10, 2 * R - delta, v, 0.0, 0);
    double v_c = energy_speed(&s.w.model, v, delta);
    CHECK(v_c > 1.05 * v); /* the stored energy counts */
    double need = fmin(collision_need(&s.w.model, v_c), reach / (0.5 * v));
    sd_dem_census c = census(&s, need / 3.0); /* 3 dt: level 1 (2 dt <= need < 4 dt) */
    CHECK_REL(c.blocks, 2.0 * 0.5 + 8.0 * top, 1e-12);
    CHECK_REL(c.ideal, 2.0 / 3.0, 1e-12);
    CHECK_NEAR(c.level0, 0.0, 0.0);
    CHECK_NEAR(c.by_contact, 2.0, 0.0);
    /* samples add up */
    sd_dem_census two = c;
    CHECK(sd_dem_step_census(&s.w.model, &s.a, s.rmin, FC, INFINITY, reach, need / 3.0, &two) == 0);
    CHECK_REL(two.blocks, 2.0 * c.blocks, 1e-12);
    CHECK_NEAR(two.samples, 2.0, 0.0);
    world_free(&s.w);
  }
  {
    /* the same contact with grain 1 frozen (and at rest, as the kernel keeps it) */
    scene s;
    const double v = 0.1, delta = 1e-3 * R;
    build(&s, 10, 2 * R - delta, v, 0.0, 1);
    s.a.frozen[1] = 1;
    s.a.vx[1] = 0.0;
    double vn = 0.5 * v, v_c = energy_speed(&s.w.model, vn, delta);
    double need = fmin(collision_need(&s.w.model, v_c), reach / vn);
    sd_dem_census c = census(&s, need);
    CHECK_NEAR(c.moving, 9.0, 0.0);
    CHECK_REL(c.blocks, 1.0 + 8.0 * top, 1e-12);
    CHECK_NEAR(c.level0, 1.0, 0.0);
    world_free(&s.w);
  }
  {
    /* one grain at rest under gravity, far from the other (no pair) */
    scene s;
    build(&s, 2, 20 * R, 0.0, -9.81, 0);
    double need = sqrt(2.0 * reach / 9.81);
    sd_dem_census c = census(&s, need / 5.0); /* level 2: 4 dt <= need < 8 dt */
    CHECK_REL(c.blocks, 2.0 * 0.25, 1e-12);
    CHECK_REL(c.ideal, 2.0 / 5.0, 1e-12);
    CHECK_NEAR(c.by_fall, 2.0, 0.0);
    world_free(&s.w);
  }
  {
    /* only the bound pair: no gain */
    scene s;
    build(&s, 2, 2 * R - 1e-3 * R, 0.1, 0.0, 0);
    double need = collision_need(&s.w.model, energy_speed(&s.w.model, 0.1, 1e-3 * R));
    sd_dem_census c = census(&s, need);
    CHECK_REL(c.moving / c.blocks, 1.0, 1e-12);
    CHECK_REL(c.moving / c.ideal, 1.0, 1e-12);
    world_free(&s.w);
  }
  return sd_test_finish("validation_dynamics_census");
}
