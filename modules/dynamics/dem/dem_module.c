/* dynamics.dem — granular dynamics of the powder: Hertz-Tsuji or linear
 * contacts, optional tangential friction and rolling resistance, gravity,
 * plane walls, velocity Verlet; dormant once the bed has settled.
 *
 * The physics is in contact.c and dem_system.c (pure functions); this file
 * binds them to the host: parameters, materials, fields, events, metrics.
 */
#include "contact.h"
#include "dem_system.h"
#include "step_census.h"

#include <math.h>
#include <slsdem/slsdem.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* the adaptive step grows by at most this factor from one step to the next */
#define STEP_GROWTH 1.2

typedef struct dem_module {
  sd_dem_model model;
  sd_dem_material *mat;
  sd_dem_scratch scratch;
  double impact_speed, fraction_collision, fraction_rayleigh;
  int adaptive;        /* step: adaptive */
  int rayleigh_given;  /* the Rayleigh cap applies to adaptive steps only when set */
  double displacement; /* largest move per step, fraction of the smallest radius */
  /* the last step's report, for the next proposal (valid when have_report) */
  int have_report;
  sd_dem_report last;
  double last_dt;
  /* the last step's closing pairs by speed (sd_dem_stats.closing_t), when
   * known (not after a restart from a checkpoint without them) */
  int have_closing;
  double last_closing[SD_DEM_CLOSING_BINS];
  /* smallest radius per material and overall, for the proposal; refreshed
   * when the particle count changes */
  double *rmin;
  double rmin_all;
  slsdem_index rmin_n;
  slsdem_index reach_checked_n; /* the count check_reach last passed (the skin is fixed) */
  double settle_energy, settle_force_ratio;
  double freeze_depth, freeze_speed; /* depth in diameters, 0: off */
  double freeze_force;               /* and net force / weight below this to freeze */
  int64_t freeze_interval;
  double blade_start; /* m */
  /* state (checkpointed) */
  double wake_time; /* s: when it was last (re)activated */
  double last_ke;   /* J per particle at the last step */
  double last_force_ratio;
  double last_overlap_rel; /* largest overlap / radius of the last step */
  double max_speed_seen;   /* m/s, since the wake */
  int64_t steps, removed, settled_count, frozen_now;
  int64_t steps_since_freeze;
  int64_t quiet_checks;  /* consecutive macro steps that met the settle test */
  int rows_changed;      /* this module changed rows after its last step */
  double particle_steps; /* sum over steps of the particles integrated (not frozen) */
  int64_t *rows;         /* scratch for removals */
  size_t rows_cap;
  /* free flight (coast): marks of the current neighbour list */
  int coast;
  uint8_t *coast_rows;
  size_t coast_cap;
  int64_t coast_builds;  /* the build the marks belong to (-1: none) */
  double coast_time;     /* s: when they were made (a retried step goes back) */
  double coast_reach;    /* fraction of the skin (parameter) */
  double coast_moved;    /* m: bound on any grain's travel since the marking */
  double coasting_steps; /* sum over steps of the rows moved in free flight */
  double coast_breaks;
  /* sd_dem_arrays.marks_version: changes when the coasting marks or the
   * frozen flags may have changed (a marking, rows this module changed, a
   * step back in time, a restore) */
  uint64_t marks_version;
  double marks_t; /* s: the time of the last step */
  /* step census (diagnostic, step_census.h): every census_interval steps, 0: off;
   * sums since the start or restart of the run (not checkpointed) */
  int64_t census_interval;
  sd_dem_census census;
  /* multi-rate steps (sd_dem_step_rates): sub-steps of the fine rows, 1: off */
  int substeps;
  double fine_steps;       /* sum over steps of the rows that took the fine sub-steps */
  sd_dem_rates last_rates; /* the last step's slow-pair inputs to the proposal */
  /* the rows' classes were made by a step (0 at the start, after a wake or a
   * restart without them: every row is coarse, so the next step is one of a
   * single rate) */
  int classes_known;
} dem_module;

static const slsdem_param_spec dem_params[] = {
    {"law", SLSDEM_PARAM_CHOICE, "hertz", 0, 0, 0, "hertz|linear", NULL,
     "normal contact: Hertz with Tsuji damping set from the restitution, or linear "
     "spring-dashpot"},
    {"simd", SLSDEM_PARAM_CHOICE, "auto", 0, 0, 0, "auto|avx512|avx2|baseline", NULL,
     "vector instructions of the contact kernel, of the pair loop (eight pairs at a time with "
     "avx512, four with avx2, on one thread or on threads that own their rows) and of the pass "
     "after it (eight grains at a time with avx512, four with avx2): "
     "auto takes the widest this CPU has; the others force one (for benchmarks and tests). "
     "Every choice gives the same bits"},
    {"ghosts", SLSDEM_PARAM_BOOL, "false", 0, 0, 0, NULL, NULL,
     "threads that own their rows copy the partners they share into one buffer at the end of "
     "each step, and read them there: it paid where a cache line took long to cross between "
     "the CPUs with the scalar pair loop, not with the eight-pair loop (docs/"
     "performance-dynamics.md); the same bits either way"},
    {"clamp_tensile", SLSDEM_PARAM_BOOL, "true", 0, 0, 0, NULL, NULL,
     "set a tensile (attractive) normal force to zero: no cohesion"},
    {"tangential", SLSDEM_PARAM_BOOL, "true", 0, 0, 0, NULL, NULL,
     "tangential spring with history and Coulomb friction (Cundall-Strack / Mindlin); off or "
     "a zero material friction makes contacts frictionless"},
    {"rolling", SLSDEM_PARAM_BOOL, "false", 0, 0, 0, NULL, NULL,
     "rolling resistance torque from the material rolling_friction"},
    {"linear_stiffness", SLSDEM_PARAM_REAL, "800.0", 0, 1e30,
     SLSDEM_PARAM_RANGED | SLSDEM_PARAM_MIN_EXCLUSIVE, NULL, "N/m",
     "linear law: normal stiffness (thesis Table III-6.1)"},
    {"linear_damping", SLSDEM_PARAM_REAL, "0.012", 0, 1e30, SLSDEM_PARAM_RANGED, NULL, "kg/s",
     "linear law: normal damping (thesis Table III-6.1; over-damped for 50 um PA12)"},
    {"linear_tangential_ratio", SLSDEM_PARAM_REAL, "0.2857142857142857", 0, 1e3,
     SLSDEM_PARAM_RANGED, NULL, "1", "linear law: tangential / normal stiffness (2/7)"},
    {"impact_speed", SLSDEM_PARAM_REAL, "1.0", 0, 1e6,
     SLSDEM_PARAM_RANGED | SLSDEM_PARAM_MIN_EXCLUSIVE, NULL, "m/s",
     "characteristic impact speed for the Hertz collision time (twice the fastest particle "
     "is used when larger)"},
    {"dt_fraction", SLSDEM_PARAM_REAL, "0.01", 0, 1,
     SLSDEM_PARAM_RANGED | SLSDEM_PARAM_MIN_EXCLUSIVE, NULL, "1",
     "step as a fraction of the collision time (Hertz at the governing impact speed, or linear)"},
    {"step", SLSDEM_PARAM_CHOICE, "adaptive", 0, 0, 0, "adaptive|fixed", NULL,
     "adaptive: before each sub-step, dt_fraction of the Hertz collision time at the largest "
     "speed any contact or closing pair carries (sqrt(vn^2 + 2 E_elastic / m*)), at most "
     "displacement x the smallest radius of travel per step: the step grows while grains fly "
     "free or rest and shrinks as they land; fixed: the collision time at impact_speed (or twice "
     "the fastest particle), capped by rayleigh_fraction, blind to the contacts"},
    {"displacement", SLSDEM_PARAM_REAL, "0.02", 0, 1,
     SLSDEM_PARAM_RANGED | SLSDEM_PARAM_MIN_EXCLUSIVE, NULL, "1",
     "adaptive: largest travel of a particle per step as a fraction of the smallest radius "
     "(keep it below half of run.skin / r_min, 0.05 by default)"},
    {"rayleigh_fraction", SLSDEM_PARAM_REAL, "0.2", 0, 10,
     SLSDEM_PARAM_RANGED | SLSDEM_PARAM_MIN_EXCLUSIVE, NULL, "1",
     "cap of the step as a fraction of the Rayleigh time (Hertz; fixed steps, or adaptive "
     "steps when given)"},
    {"settle_energy", SLSDEM_PARAM_REAL, "1.0e-15", 0, 1e30, SLSDEM_PARAM_RANGED, NULL, "J",
     "bed.settled when the mean kinetic energy per particle falls below this"},
    {"settle_force_ratio", SLSDEM_PARAM_REAL, "0.2", 0, 1e30, SLSDEM_PARAM_RANGED, NULL, "1",
     "and when the mean net force per particle is below this fraction of its weight (static "
     "balance; a particle at rest in the air has 1)"},
    {"freeze_depth", SLSDEM_PARAM_REAL, "0.0", 0, 1e6, SLSDEM_PARAM_RANGED, NULL, "diameters",
     "particles deeper than this below the local surface and slower than freeze_speed are "
     "not integrated (0: off)"},
    {"freeze_speed", SLSDEM_PARAM_REAL, "1.0e-3", 0, 1e6, SLSDEM_PARAM_RANGED, NULL, "m/s",
     "speed below which a deep particle is frozen"},
    {"freeze_force", SLSDEM_PARAM_REAL, "1.0", 0, 1e6, SLSDEM_PARAM_RANGED, NULL, "1",
     "and touching a grain or a wall with a net force below this fraction of its weight"},
    {"blade", SLSDEM_PARAM_BOOL, "false", 0, 0, 0, NULL, NULL,
     "recoater blade: a thin rigid vertical plate (normal x) that sweeps along +x after each "
     "wake (layer.deposit), pushing the grains it meets"},
    {"blade_speed", SLSDEM_PARAM_REAL, "0.05", 0, 100, SLSDEM_PARAM_RANGED, NULL, "m/s",
     "blade speed along +x"},
    {"blade_height", SLSDEM_PARAM_REAL, "0.0", -1e3, 1e3, SLSDEM_PARAM_RANGED, NULL, "m",
     "z of the blade's lower edge (the gap above the floor sets the layer)"},
    {"blade_start", SLSDEM_PARAM_REAL, "0.0", -1e3, 1e3, SLSDEM_PARAM_RANGED, NULL, "m",
     "x of the blade at the wake"},
    {"coast", SLSDEM_PARAM_BOOL, "true", 0, 0, 0, NULL, NULL,
     "free flight: after each neighbour rebuild, grains that cannot touch anything before the "
     "next one (no listed pair in contact or closing, none within the skin of a wall, and the "
     "same for their listed partners) move ballistically in a lean pass and skip the contact "
     "loop; the results are bit for bit those without it"},
    {"coast_reach", SLSDEM_PARAM_REAL, "0.0", 0, 1, SLSDEM_PARAM_RANGED, NULL, "1",
     "free flight also for grains whose listed pairs are farther than twice this fraction of "
     "the skin (or, nearer, not closing on a free partner), for as long as no grain has "
     "travelled that far since the marking; the step proposal then no longer sees those far "
     "pairs, so the steps (and bits) differ from a run without it; 0: only grains free until "
     "the next rebuild (the same bits)"},
    {"freeze_interval", SLSDEM_PARAM_INT, "1000", 1, 1e12, SLSDEM_PARAM_RANGED, NULL, "steps",
     "steps between re-evaluations of the frozen set"},
    {"multirate", SLSDEM_PARAM_INT, "1", 1, 64, SLSDEM_PARAM_RANGED, NULL, "sub-steps",
     "multi-rate steps (r-RESPA split by pair; module README, \"Multi-rate steps\"): grains "
     "whose contacts or closing pairs need the adaptive step take this many sub-steps per step, "
     "the rest one step this many times longer, as long as their own contacts allow it; 1: one "
     "rate. Adaptive steps, one thread, the Hertz law without rolling resistance. Measured on "
     "the thesis bed: faster in the pour, slower on a settled bed (docs/performance-dynamics.md)"},
    {"census_interval", SLSDEM_PARAM_INT, "0", 0, 1e12, SLSDEM_PARAM_RANGED, NULL, "steps",
     "diagnostic: every this many steps, the step each moving grain would need on its own "
     "(the adaptive rule on its contacts, closing pairs, walls and travel); the metrics "
     "census_gain_blocks and census_gain_ideal give the most a multi-rate integrator could "
     "save over the one global step (the run itself is unchanged); 0: off"},
};

static const slsdem_param_spec dem_material_props[] = {
    {"density", SLSDEM_PARAM_REAL, NULL, 0, 0, 0, NULL, "kg/m^3", "solid density"},
    {"youngs_modulus", SLSDEM_PARAM_REAL, NULL, 0, 0, 0, NULL, "Pa", "Young's modulus"},
    {"poisson_ratio", SLSDEM_PARAM_REAL, "0.3", 0, 0, 0, NULL, "1", "Poisson ratio"},
    {"restitution", SLSDEM_PARAM_REAL, "0.5", 0, 0, 0, NULL, "1",
     "normal coefficient of restitution (pairs: geometric mean)"},
    {"friction", SLSDEM_PARAM_REAL, "0.0", 0, 0, 0, NULL, "1", "Coulomb sliding friction"},
    {"rolling_friction", SLSDEM_PARAM_REAL, "0.0", 0, 0, 0, NULL, "1",
     "rolling resistance coefficient (torque mu_r R* F_n)"},
};

static const slsdem_field_spec dem_fields[] = {
    {"position", SLSDEM_FIELD_REAL, 3, "m", SLSDEM_READ | SLSDEM_WRITE, 0, 0.0,
     "integrated by velocity Verlet"},
    {"velocity", SLSDEM_FIELD_REAL, 3, "m/s", SLSDEM_CREATE,
     SLSDEM_FIELD_CHECKPOINT | SLSDEM_FIELD_OUTPUT, 0.0,
     "between steps: v at half a step before the positions' time (leapfrog storage)"},
    {"force", SLSDEM_FIELD_REAL, 3, "N", SLSDEM_CREATE,
     SLSDEM_FIELD_CHECKPOINT | SLSDEM_FIELD_OUTPUT, 0.0,
     "contact + wall + gravity force of the last step"},
    {"angular_velocity", SLSDEM_FIELD_REAL, 3, "rad/s", SLSDEM_CREATE,
     SLSDEM_FIELD_CHECKPOINT | SLSDEM_FIELD_OUTPUT, 0.0,
     "spin (integrated when tangential or rolling is on)"},
    {"torque", SLSDEM_FIELD_REAL, 3, "N m", SLSDEM_CREATE, SLSDEM_FIELD_CHECKPOINT, 0.0,
     "torque of the last step"},
    {"dynamics.dem.frozen", SLSDEM_FIELD_INT32, 1, "1", SLSDEM_CREATE,
     SLSDEM_FIELD_CHECKPOINT | SLSDEM_FIELD_OUTPUT, 0.0,
     "1: deep and at rest, not integrated (freeze_depth)"},
    {"dynamics.dem.rate_mean_velocity", SLSDEM_FIELD_REAL, 3, "m/s", SLSDEM_CREATE, 0, 0.0,
     "multi-rate steps: a fine row's mean velocity over its last sub-steps (checkpointed in the "
     "module's state)"},
    {"dynamics.dem.rate_mean_spin", SLSDEM_FIELD_REAL, 3, "rad/s", SLSDEM_CREATE, 0, 0.0,
     "multi-rate steps: a fine row's mean angular velocity over its last sub-steps "
     "(checkpointed in the module's state)"},
    {"dynamics.dem.rate_class", SLSDEM_FIELD_INT32, 1, "1", SLSDEM_CREATE, 0, 0.0,
     "multi-rate steps: bit 0 fine in the last step, bit 1 fine in the next one (checkpointed "
     "in the module's state, with the fine step they refer to)"},
};

static const slsdem_field_spec dem_pair_fields[] = {
    {"dynamics.dem.tangential_spring", SLSDEM_FIELD_REAL, 3, "m", SLSDEM_CREATE,
     SLSDEM_FIELD_CHECKPOINT, 0.0, "tangential spring elongation (history) of a contact"},
};

static const char *const dem_events[] = {"layer.deposit"};

static void dem_destroy(void *self) {
  dem_module *m = self;
  if (!m)
    return;
  sd_dem_model_free(&m->model);
  sd_dem_scratch_free(&m->scratch);
  free(m->mat);
  free(m->rmin);
  free(m->rows);
  free(m->coast_rows);
  free(m);
}

static int dem_create(const slsdem_host *host, void **self) {
  slsdem_host_ctx *ctx = host->ctx;
  dem_module *m = calloc(1, sizeof *m);
  if (!m) {
    host->report(ctx, SLSDEM_ERR_NOMEM, "out of memory", NULL, NULL);
    return SLSDEM_ERR_NOMEM;
  }
  *self = m;
  sd_dem_model *md = &m->model;
  md->law = strcmp(host->param_string(ctx, "law"), "linear") == 0 ? SD_DEM_LINEAR : SD_DEM_HERTZ;
  md->clamp = host->param_bool(ctx, "clamp_tensile");
  {
    const char *simd = host->param_string(ctx, "simd");
    md->simd = strcmp(simd, "avx512") == 0     ? SD_DEM_SIMD_AVX512
               : strcmp(simd, "avx2") == 0     ? SD_DEM_SIMD_AVX2
               : strcmp(simd, "baseline") == 0 ? SD_DEM_SIMD_BASELINE
                                               : SD_DEM_SIMD_AUTO;
    if (!sd_dem_simd_supported(md->simd)) {
      char detail[160];
      snprintf(detail, sizeof detail, "simd: %s asks for instructions this CPU or build lacks",
               simd);
      host->report(ctx, SLSDEM_ERR_INVALID, "the contact kernel cannot use these instructions",
                   detail, "set simd: auto (the widest this CPU has) or simd: baseline");
      return SLSDEM_ERR_INVALID;
    }
  }
  md->ghosts = host->param_bool(ctx, "ghosts");
  md->tangential = host->param_bool(ctx, "tangential");
  md->rolling = host->param_bool(ctx, "rolling");
  md->linear_k = host->param_real(ctx, "linear_stiffness");
  md->linear_c = host->param_real(ctx, "linear_damping");
  md->linear_kt_ratio = host->param_real(ctx, "linear_tangential_ratio");
  m->impact_speed = host->param_real(ctx, "impact_speed");
  m->fraction_collision = host->param_real(ctx, "dt_fraction");
  m->fraction_rayleigh = host->param_real(ctx, "rayleigh_fraction");
  m->adaptive = strcmp(host->param_string(ctx, "step"), "adaptive") == 0;
  /* the kernel leaves out of the closing stats the pairs whose bound this
   * cap makes moot (sd_dem_model.growth_cap) */
  m->model.growth_cap = m->adaptive ? STEP_GROWTH : 0.0;
  m->rayleigh_given = host->param_given(ctx, "rayleigh_fraction");
  m->displacement = host->param_real(ctx, "displacement");
  m->settle_energy = host->param_real(ctx, "settle_energy");
  m->settle_force_ratio = host->param_real(ctx, "settle_force_ratio");
  m->freeze_depth = host->param_real(ctx, "freeze_depth");
  m->freeze_speed = host->param_real(ctx, "freeze_speed");
  m->freeze_force = host->param_real(ctx, "freeze_force");
  m->freeze_interval = host->param_int(ctx, "freeze_interval");
  m->coast = host->param_bool(ctx, "coast") && SLSDEM_HOST_HAS(host, neighbour_builds);
  m->coast_builds = -1;
  m->coast_reach = host->param_real(ctx, "coast_reach");
  m->census_interval = host->param_int(ctx, "census_interval");
  m->substeps = (int)host->param_int(ctx, "multirate");
  md->blade = host->param_bool(ctx, "blade");
  md->blade_v = host->param_real(ctx, "blade_speed");
  md->blade_z = host->param_real(ctx, "blade_height");
  m->blade_start = host->param_real(ctx, "blade_start");
  md->blade_x = m->blade_start;
  md->threads = SLSDEM_HOST_HAS(host, thread_count) ? host->thread_count(ctx) : 1;
  if (md->threads < 1)
    md->threads = 1;

  const slsdem_scene *sc = host->scene(ctx);
  for (int a = 0; a < 3; a++) {
    md->lo[a] = sc->lo[a];
    md->hi[a] = sc->hi[a];
    md->length[a] = sc->hi[a] - sc->lo[a];
    md->periodic[a] = sc->boundary[a] == SLSDEM_BOUNDARY_PERIODIC;
    md->wall[a] = sc->boundary[a] == SLSDEM_BOUNDARY_WALL;
    md->gravity[a] = sc->gravity[a];
  }
  int32_t nm = host->material_count(ctx);
  md->n_materials = nm;
  m->mat = calloc((size_t)(nm > 0 ? nm : 1), sizeof *m->mat);
  if (!m->mat) {
    host->report(ctx, SLSDEM_ERR_NOMEM, "out of memory", NULL, NULL);
    return SLSDEM_ERR_NOMEM;
  }
  md->mat = m->mat;
  m->rmin = calloc((size_t)(nm > 0 ? nm : 1), sizeof *m->rmin);
  if (!m->rmin) {
    host->report(ctx, SLSDEM_ERR_NOMEM, "out of memory", NULL, NULL);
    return SLSDEM_ERR_NOMEM;
  }
  m->rmin_n = -1;
  m->reach_checked_n = -1;
  int any_friction = 0, any_rolling = 0;
  for (int32_t k = 0; k < nm; k++) {
    sd_dem_material *t = &m->mat[k];
    t->density = host->material_real(ctx, k, "density");
    t->youngs = host->material_real(ctx, k, "youngs_modulus");
    t->poisson = host->material_real(ctx, k, "poisson_ratio");
    t->restitution = host->material_real(ctx, k, "restitution");
    t->friction = host->material_real(ctx, k, "friction");
    t->rolling_friction = host->material_real(ctx, k, "rolling_friction");
    char detail[256];
    const char *bad = NULL;
    if (!(t->density > 0.0) || !isfinite(t->density))
      bad = "density must be > 0";
    else if (!(t->youngs > 0.0) || !isfinite(t->youngs))
      bad = "youngs_modulus must be > 0";
    else if (!(t->poisson > -1.0 && t->poisson < 0.5))
      bad = "poisson_ratio must lie in (-1, 0.5)";
    else if (!(t->restitution > 0.0 && t->restitution <= 1.0))
      bad = "restitution must lie in (0, 1]";
    else if (!(t->friction >= 0.0) || !(t->rolling_friction >= 0.0))
      bad = "friction and rolling_friction must be >= 0";
    if (bad) {
      snprintf(detail, sizeof detail, "material '%s': %s", host->material_name(ctx, k), bad);
      host->report(ctx, SLSDEM_ERR_INVALID, "invalid material for dynamics.dem", detail,
                   "set the property in the material's mapping");
      return SLSDEM_ERR_INVALID;
    }
    any_friction |= t->friction > 0.0;
    any_rolling |= t->rolling_friction > 0.0;
  }
  md->tangential = md->tangential && any_friction;
  md->rolling = md->rolling && any_rolling;
  if (m->substeps > 1) {
    const char *why =
        md->threads > 1
            ? "it runs on one thread only and this run has more (run.threads, --threads)"
        : md->law != SD_DEM_HERTZ ? "it supports the Hertz law only"
        : md->rolling             ? "it does not support rolling resistance"
        : !m->adaptive            ? "it needs adaptive steps"
                                  : NULL;
    if (why) {
      char detail[200];
      snprintf(detail, sizeof detail, "multirate: %d asks for multi-rate steps, but %s",
               m->substeps, why);
      host->report(ctx, SLSDEM_ERR_INVALID, "multi-rate steps cannot run this model", detail,
                   "set multirate: 1, or run with --threads 1, law: hertz, rolling: false and "
                   "step: adaptive");
      return SLSDEM_ERR_INVALID;
    }
  }
  int rc = sd_dem_model_prepare(md);
  if (rc) {
    host->report(ctx, rc, "restitution not reachable with Tsuji damping",
                 md->clamp ? "with clamped tensile forces the restitution cannot go below ~0.05"
                           : NULL,
                 "raise the material's restitution or set clamp_tensile: false");
    return rc;
  }
  return SLSDEM_OK;
}

/* Binds the current views; 0 if a required field is missing. */
static int bind(dem_module *m, const slsdem_host *host, sd_dem_arrays *a) {
  slsdem_host_ctx *ctx = host->ctx;
  memset(a, 0, sizeof *a);
  a->n = (size_t)host->particle_count(ctx);
  a->x = host->field_real(ctx, "position", 0);
  a->y = host->field_real(ctx, "position", 1);
  a->z = host->field_real(ctx, "position", 2);
  a->vx = host->field_real(ctx, "velocity", 0);
  a->vy = host->field_real(ctx, "velocity", 1);
  a->vz = host->field_real(ctx, "velocity", 2);
  a->fx = host->field_real(ctx, "force", 0);
  a->fy = host->field_real(ctx, "force", 1);
  a->fz = host->field_real(ctx, "force", 2);
  if (m->model.rotation) {
    a->wx = host->field_real(ctx, "angular_velocity", 0);
    a->wy = host->field_real(ctx, "angular_velocity", 1);
    a->wz = host->field_real(ctx, "angular_velocity", 2);
    a->tx = host->field_real(ctx, "torque", 0);
    a->ty = host->field_real(ctx, "torque", 1);
    a->tz = host->field_real(ctx, "torque", 2);
  }
  a->r = host->field_real(ctx, "radius", 0);
  a->mat = host->field_int32(ctx, "material", 0);
  a->frozen = m->freeze_depth > 0.0 ? host->field_int32(ctx, "dynamics.dem.frozen", 0) : NULL;
  slsdem_index np = 0;
  a->pairs = host->pairs(ctx, &np);
  a->n_pairs = (size_t)np;
  if (m->model.tangential) {
    a->hx = host->pair_real(ctx, "dynamics.dem.tangential_spring", 0);
    a->hy = host->pair_real(ctx, "dynamics.dem.tangential_spring", 1);
    a->hz = host->pair_real(ctx, "dynamics.dem.tangential_spring", 2);
  }
  if (a->n == 0)
    return 1;
  return a->x && a->vx && a->fx && a->r && a->mat && (!m->model.rotation || a->wx) &&
         (!m->model.tangential || a->n_pairs == 0 || a->hx);
}

/* Smallest radius per material and overall (only when the count changed:
 * deposits and removals change it; sintering growth only enlarges radii). */
static void refresh_radii(dem_module *m, const sd_dem_arrays *a) {
  if ((slsdem_index)a->n == m->rmin_n)
    return;
  sd_dem_min_radii(&m->model, a, m->rmin);
  m->rmin_all = INFINITY;
  for (int32_t k = 0; k < m->model.n_materials; k++)
    m->rmin_all = fmin(m->rmin_all, m->rmin[k]);
  m->rmin_n = (slsdem_index)a->n;
}

/* The closing pairs' bound by speed bins (sd_dem_stats.closing_t): each
 * bin's pairs either do not close within the step or the step resolves the
 * impact of the bin's top speed. Never below the bound of the largest speed
 * and the shortest time together (approach_speed, approach_time), which two
 * different pairs may hold. */
static double closing_rule(const dem_module *m, const double *closing_t, double approach_speed) {
  const double fc = m->fraction_collision;
  const double fr = m->rayleigh_given ? m->fraction_rayleigh : INFINITY;
  double dt = INFINITY;
  for (int k = 0; k < SD_DEM_CLOSING_BINS; k++)
    if (closing_t[k] < INFINITY)
      dt = fmin(dt, sd_dem_closing_dt(&m->model, m->rmin, closing_t[k] - m->last_dt,
                                      sd_dem_closing_bin_top(k, approach_speed), fc, fr));
  return dt;
}

/* The adaptive rule's bound from contacts and closing pairs: contacts
 * (count) whose largest speed is contact_speed, closing pairs whose largest
 * closing speed is approach_speed and shortest time to contact approach_time
 * (and by speed in closing_t, NULL: not known). */
static double contact_rule(const dem_module *m, long long contacts, double contact_speed,
                           double approach_speed, double approach_time, const double *closing_t) {
  const sd_dem_model *md = &m->model;
  const double fc = m->fraction_collision;
  const double fr = m->rayleigh_given ? m->fraction_rayleigh : INFINITY;
  double dt = INFINITY;
  /* contacts: the collision time at the speed their energy stands for */
  if (contacts > 0)
    dt = sd_dem_stable_dt_for(md, m->rmin, fmax(contact_speed, 1e-12), fc, fr);
  /* closing pairs: either the gap does not close within the step, or the
   * step resolves the impact it leads to. The gaps were measured at the start
   * of the last step: that step's drift has closed them by last_dt since. */
  if (approach_speed > 0.0)
    dt = fmin(dt, closing_t ? closing_rule(m, closing_t, approach_speed)
                            : sd_dem_closing_dt(md, m->rmin, approach_time - m->last_dt,
                                                approach_speed, fc, fr));
  return dt;
}

/* Adaptive step from the last step's report (O(materials)). Multi-rate
 * steps: the step is substeps times the rule over all pairs (so that the
 * fine sub-steps follow it) and at most the rule over the slow pairs. */
static double adaptive_dt(const dem_module *m) {
  const sd_dem_model *md = &m->model;
  const sd_dem_report *r = &m->last;
  const double fc = m->fraction_collision;
  const double fr = m->rayleigh_given ? m->fraction_rayleigh : INFINITY;
  double dt = contact_rule(m, r->contacts, r->contact_speed, r->approach_speed, r->approach_time,
                           m->have_closing ? m->last_closing : NULL);
  if (m->substeps > 1 && m->classes_known)
    /* the slow closing pairs are not asked: the rule pairs the largest
     * closing speed with the shortest time to contact, which two different
     * pairs may hold, and the classes already hold every pair that closes
     * fast and soon among the fine ones */
    dt =
        fmin(m->substeps * dt, contact_rule(m, m->last_rates.slow_contacts,
                                            m->last_rates.slow_contact_speed, 0.0, INFINITY, NULL));
  if (md->blade && md->blade_v > 0.0)
    dt = fmin(dt, sd_dem_stable_dt_for(md, m->rmin, md->blade_v, fc, fr));
  /* travel per step: the neighbour list must see every pair before it closes */
  double reach = m->displacement * m->rmin_all;
  if (r->max_speed > 0.0)
    dt = fmin(dt, reach / r->max_speed);
  double g = sqrt(md->gravity[0] * md->gravity[0] + md->gravity[1] * md->gravity[1] +
                  md->gravity[2] * md->gravity[2]);
  if (g > 0.0)
    dt = fmin(dt, sqrt(2.0 * reach / g));
  if (md->blade && md->blade_v > 0.0)
    dt = fmin(dt, reach / md->blade_v);
  /* growth of at most 20 % per step: one quiet step does not license a
   * jump, and the neighbour list's early rebuild allows for 25 % */
  if (m->last_dt > 0.0)
    dt = fmin(dt, STEP_GROWTH * m->last_dt);
  return dt;
}

static double dem_propose_dt(void *self, const slsdem_host *host, double t) {
  (void)t;
  dem_module *m = self;
  sd_dem_arrays a;
  bind(m, host, &a);
  if (a.n == 0)
    return INFINITY;
  refresh_radii(m, &a);
  if (m->adaptive && m->have_report)
    return adaptive_dt(m);
  /* fixed steps, and the first step after a wake (no report yet): the
   * collision time at the characteristic speed, twice the fastest particle,
   * or the speed the overlaps present would give */
  double v = fmax(m->impact_speed, 2.0 * m->max_speed_seen);
  double ov = m->last_overlap_rel;
  if (!m->have_report) /* after a wake or an insertion: look at the overlaps now */
    ov = fmax(ov, sd_dem_max_overlap(&m->model, &a));
  v = fmax(v, sd_dem_overlap_speed_for(&m->model, m->rmin, ov));
  return sd_dem_stable_dt_for(&m->model, m->rmin, v, m->fraction_collision, m->fraction_rayleigh);
}

/* The travel bound (displacement x the smallest radius per sub-step) keeps
 * the shared pair list valid only while it stays below half the list's skin:
 * two grains closing head-on must not cross the skin between two checks, or a
 * pair could close unseen. A pipeline that sets run.skin too thin for its
 * grains is refused, not run wrong. */
static int check_reach(dem_module *m, const slsdem_host *host, const sd_dem_arrays *a) {
  if (!SLSDEM_HOST_HAS(host, neighbour_builds))
    return 0;
  double skin = 0.0;
  (void)host->neighbour_builds(host->ctx, &skin);
  refresh_radii(m, a);
  double reach = m->displacement * m->rmin_all;
  if (!isfinite(reach) || reach < 0.5 * skin) {
    m->reach_checked_n = (slsdem_index)a->n;
    return 0;
  }
  char message[200], detail[200], hint[240];
  snprintf(message, sizeof message,
           "the travel per sub-step, displacement %g x the smallest radius %g m = %g m, is not "
           "below half (%g m) of the neighbour skin run.skin = %g m",
           m->displacement, m->rmin_all, reach, 0.5 * skin, skin);
  snprintf(detail, sizeof detail,
           "two grains closing head-on could cross the skin between two checks of the pair "
           "list, and a contact would be missed");
  snprintf(hint, sizeof hint,
           "set modules.dynamics.dem.displacement to less than %.3g (now %g), or run.skin to "
           "more than %.3g m (0 takes a tenth of the smallest radius)",
           0.5 * skin / m->rmin_all, m->displacement, 2.0 * reach);
  host->report(host->ctx, SLSDEM_ERR_INVALID, message, detail, hint);
  return SLSDEM_ERR_INVALID;
}

static int dem_setup(void *self, const slsdem_host *host) {
  dem_module *m = self;
  m->wake_time = host->time(host->ctx);
  /* refused before the run writes anything; dem_motion checks again, since
   * the smallest radius (taken when the count changes) rises when the
   * smallest grains leave through an open side */
  sd_dem_arrays a;
  if (bind(m, host, &a) && a.n > 0) {
    int refused = check_reach(m, host, &a);
    if (refused)
      return refused;
  }
  /* the contact list must reach overlapping pairs only: no extra reach */
  return SLSDEM_OK;
}

static void wake(dem_module *m, const slsdem_host *host) {
  m->wake_time = host->time(host->ctx);
  m->max_speed_seen = 0.0;
  m->scratch.primed = 0;                      /* velocities are taken as full-step values */
  m->steps_since_freeze = m->freeze_interval; /* re-evaluate at once */
  m->model.blade_x = m->blade_start;          /* a new sweep */
  m->have_report = 0;                         /* new grains: look at them first */
  m->quiet_checks = 0;
  m->last_dt = 0.0;
  m->classes_known = 0; /* the new grains are coarse */
  host->set_active(host->ctx, 1);
}

static int dem_event(void *self, const slsdem_host *host, const slsdem_event *ev) {
  if (strcmp(ev->name, "layer.deposit") == 0)
    wake(self, host);
  return SLSDEM_OK;
}

/* Component c (0..5) of the rows' mean motion: velocity, then spin. */
static double *mean_motion_field(const slsdem_host *host, int c) {
  return host->field_real(
      host->ctx, c < 3 ? "dynamics.dem.rate_mean_velocity" : "dynamics.dem.rate_mean_spin", c % 3);
}

/* The classes and thresholds of a multi-rate step of length dt (sd_dem_rate_thresholds). */
static int rate_classes(dem_module *m, const slsdem_host *host, double dt, sd_dem_rates *r) {
  r->substeps = m->substeps;
  r->classes = host->field_int32(host->ctx, "dynamics.dem.rate_class", 0);
  if (!r->classes)
    return SLSDEM_ERR_INTERNAL;
  for (int c = 0; c < 6; c++)
    if (!(r->mean_motion[c] = mean_motion_field(host, c)))
      return SLSDEM_ERR_INTERNAL;
  sd_dem_rate_thresholds(&m->model, m->rmin, m->fraction_collision,
                         m->rayleigh_given ? m->fraction_rayleigh : INFINITY, dt, r);
  return 0;
}

static int dem_motion(void *self, const slsdem_host *host, const slsdem_step *step) {
  dem_module *m = self;
  slsdem_host_ctx *ctx = host->ctx;
  sd_dem_arrays a;
  if (!bind(m, host, &a)) {
    host->report(ctx, SLSDEM_ERR_INTERNAL, "a declared field is missing", NULL, NULL);
    return SLSDEM_ERR_INTERNAL;
  }
  if (a.n == 0)
    return SLSDEM_OK;
  /* the smallest radius changes only with the count; the skin not at all */
  if ((slsdem_index)a.n != m->reach_checked_n) {
    int refused = check_reach(m, host, &a);
    if (refused)
      return refused;
  }
  if (m->model.blade)
    m->model.blade_x = m->blade_start + m->model.blade_v * (step->t - m->wake_time);
  /* within a macro step no other module runs between two sub-steps: the
   * rows are as the last sub-step left them unless this module changed them
   * (removals, freezing) or the blade moved */
  a.continues = step->substep > 0 && !m->rows_changed && !m->model.blade;
  if (m->rows_changed || step->t < m->marks_t || m->marks_version == 0)
    m->marks_version++;
  m->marks_t = step->t;
  m->rows_changed = 0;
  a.no_balance = step->substep != step->nsub - 1; /* the settle test reads it on the last */
  if (SLSDEM_HOST_HAS(host, neighbour_builds)) {
    double skin_unused;
    a.pairs_version = (uint64_t)host->neighbour_builds(ctx, &skin_unused);
  }
  if (m->coast) {
    double skin = 0.0;
    int64_t builds = host->neighbour_builds(ctx, &skin);
    if (m->coast_cap < a.n) {
      uint8_t *c = realloc(m->coast_rows, a.n);
      if (!c) {
        host->report(ctx, SLSDEM_ERR_NOMEM, "out of memory", NULL, NULL);
        return SLSDEM_ERR_NOMEM;
      }
      m->coast_rows = c;
      m->coast_cap = a.n;
    }
    double reach = m->coast_reach * skin;
    if (builds != m->coast_builds || step->t < m->coast_time ||
        (reach > 0.0 && m->coast_moved > reach)) {
      (void)sd_dem_mark_coasting(&m->model, &a, skin, reach, m->coast_rows);
      m->coast_moved = 0.0;
      m->coast_builds = builds;
      m->coast_time = step->t;
      m->marks_version++;
      a.continues = 0; /* rows that coasted have no packed row */
    }
    a.coast = m->coast_rows;
  }
  a.marks_version = m->marks_version;
  sd_dem_report rep;
  int rc;
  if (m->substeps > 1) {
    sd_dem_rates *rates = &m->last_rates;
    rc = rate_classes(m, host, step->dt, rates);
    if (rc == 0)
      rc = sd_dem_step_rates(&m->model, &a, &m->scratch, step->dt, rates, 0, &rep);
    m->classes_known = 1;
  } else
    rc = sd_dem_step(&m->model, &a, &m->scratch, step->dt, 0, &rep);
  if (rc) {
    host->report(ctx, rc, "out of memory in the contact loop", NULL, NULL);
    return rc;
  }
  m->steps++;
  if (m->substeps > 1) {
    m->particle_steps += (double)(m->substeps - 1) * (double)m->last_rates.n_fine;
    m->fine_steps += (double)m->last_rates.n_fine;
  }
  m->particle_steps += (double)rep.n_moving;
  m->coasting_steps += (double)rep.n_coasting;
  m->coast_moved += step->dt * rep.max_drift_speed;
  if (rep.coast_breaks) { /* the premise failed (never expected): classify anew */
    m->coast_breaks += (double)rep.coast_breaks;
    m->coast_builds = -1;
  }
  if (rep.nonfinite) {
    host->report(ctx, SLSDEM_ERR_NUMERIC, "non-finite force or velocity",
                 "a contact produced an infinite or NaN force",
                 "check the materials; lower dt_fraction");
    return SLSDEM_ERR_NUMERIC;
  }
  if (SLSDEM_HOST_HAS(host, moved_at_most)) /* the clock may then skip reading the rows */
    host->moved_at_most(ctx, sd_dem_moved_bound(&m->model, step->dt, &rep));
  if (m->census_interval > 0 && m->steps % m->census_interval == 0) {
    refresh_radii(m, &a);
    rc = sd_dem_step_census(&m->model, &a, m->rmin, m->fraction_collision,
                            m->rayleigh_given ? m->fraction_rayleigh : INFINITY,
                            m->displacement * m->rmin_all, step->dt, &m->census);
    if (rc) {
      host->report(ctx, rc, "out of memory in the step census", NULL, NULL);
      return rc;
    }
  }
  /* after the step: the forces are those of the present positions */
  if (a.frozen && ++m->steps_since_freeze >= m->freeze_interval) {
    double dmin = INFINITY;
    for (size_t i = 0; i < a.n; i++)
      dmin = fmin(dmin, 2.0 * a.r[i]);
    m->frozen_now = (int64_t)sd_dem_update_frozen(&m->model, &a, m->freeze_depth * dmin, 2.0 * dmin,
                                                  m->freeze_speed, m->freeze_force);
    m->rows_changed = 1;
    m->steps_since_freeze = 0;
  }
  m->max_speed_seen = fmax(m->max_speed_seen, rep.max_speed);
  m->last = rep;
  memcpy(m->last_closing, m->scratch.closing_t, sizeof m->last_closing);
  m->have_closing = 1;
  m->last_dt = step->dt;
  m->have_report = 1;
  m->last_ke = rep.kinetic / (double)a.n;
  m->last_force_ratio = rep.force_ratio;
  m->last_overlap_rel = rep.max_overlap_rel;

  /* particles beyond an open side: removed and counted, never dropped */
  if (m->rows_cap < a.n) {
    int64_t *r = realloc(m->rows, a.n * sizeof *r);
    if (!r) {
      host->report(ctx, SLSDEM_ERR_NOMEM, "out of memory", NULL, NULL);
      return SLSDEM_ERR_NOMEM;
    }
    m->rows = r;
    m->rows_cap = a.n;
  }
  size_t k = sd_dem_outside_open(&m->model, &a, m->rows);
  if (k > 0) {
    rc = host->remove_particles(ctx, (slsdem_index)k, (const slsdem_index *)m->rows,
                                "dynamics.dem: left the domain through an open side");
    if (rc) {
      host->report(ctx, rc, "could not remove particles that left the domain", NULL, NULL);
      return rc;
    }
    m->removed += (int64_t)k;
    m->rows_changed = 1;
  }

  /* settling: only on the last sub-step of a macro step */
  if (step->substep == step->nsub - 1) {
    double t = step->t + step->dt;
    /* a sweeping blade keeps the bed awake until it has crossed the domain */
    int sweeping = m->model.blade && m->model.blade_v > 0.0 && m->model.blade_x < m->model.hi[0];
    int quiet =
        !sweeping && m->last_ke < m->settle_energy && m->last_force_ratio < m->settle_force_ratio;
    /* two quiet checks in a row: one can fall on the turning point of a
     * collision, where the kinetic energy passes through zero */
    m->quiet_checks = quiet ? m->quiet_checks + 1 : 0;
    if (m->quiet_checks >= 2) {
      m->quiet_checks = 0;
      m->settled_count++;
      host->metric_set(ctx, "settle_time", t - m->wake_time, "s");
      host->log(ctx, SLSDEM_LOG_INFO, "bed settled: going dormant until the next layer");
      rc = host->raise_event(ctx, "bed.settled", m->settled_count - 1);
      if (rc) {
        host->report(ctx, rc, "could not raise bed.settled", NULL, NULL);
        return rc;
      }
      host->set_active(ctx, 0);
    }
    host->series_add(ctx, "kinetic_energy_per_particle", m->last_ke, "J");
    host->series_add(ctx, "force_ratio", m->last_force_ratio, "1");
  }
  return SLSDEM_OK;
}

/* module-global state for checkpoints */
typedef struct dem_saved {
  double wake_time, last_ke, last_force_ratio, max_speed_seen, dt_prev;
  int64_t steps, removed, settled_count, frozen_now, steps_since_freeze;
  int32_t primed, have_report;
  int64_t quiet_checks;
  double particle_steps;
  sd_dem_report last; /* the adaptive proposal's input */
  double last_dt;
  double coasting_steps;
} dem_saved;

static int dem_save(void *self, const slsdem_host *host) {
  dem_module *m = self;
  dem_saved s;
  memset(&s, 0, sizeof s); /* no padding bytes of garbage in the checkpoint */
  s.wake_time = m->wake_time;
  s.last_ke = m->last_ke;
  s.last_force_ratio = m->last_force_ratio;
  s.max_speed_seen = m->max_speed_seen;
  s.dt_prev = m->scratch.dt_prev;
  s.steps = m->steps;
  s.removed = m->removed;
  s.settled_count = m->settled_count;
  s.frozen_now = m->frozen_now;
  s.steps_since_freeze = m->steps_since_freeze;
  s.primed = m->scratch.primed;
  s.have_report = m->have_report;
  s.quiet_checks = m->quiet_checks;
  s.particle_steps = m->particle_steps;
  s.last = m->last;
  s.last_dt = m->last_dt;
  s.coasting_steps = m->coasting_steps;
  int rc = host->state_write(host->ctx, "state", &s, sizeof s);
  if (rc == 0 && m->have_closing)
    rc = host->state_write(host->ctx, "closing", m->last_closing, sizeof m->last_closing);
  if (rc == 0 && m->substeps > 1) {
    /* the rows' rate classes and the fine step they refer to: a restart
     * kicks every row as the run would have */
    const sd_dem_rates *lr = &m->last_rates;
    double rates[4] = {m->scratch.dt_fine_prev, m->fine_steps, lr->slow_contact_speed,
                       (double)lr->slow_contacts};
    size_t n = (size_t)host->particle_count(host->ctx);
    const int32_t *classes = host->field_int32(host->ctx, "dynamics.dem.rate_class", 0);
    rc = host->state_write(host->ctx, "rates", rates, sizeof rates);
    if (rc == 0 && n > 0 && classes)
      rc = host->state_write(host->ctx, "rate_classes", classes, n * sizeof *classes);
    for (int c = 0; c < 6 && rc == 0 && n > 0; c++) {
      char key[32];
      snprintf(key, sizeof key, "rate_mean_motion.%d", c);
      const double *mm = mean_motion_field(host, c);
      rc = mm ? host->state_write(host->ctx, key, mm, n * sizeof *mm) : SLSDEM_ERR_INTERNAL;
    }
  }
  return rc;
}

static int dem_load(void *self, const slsdem_host *host) {
  dem_module *m = self;
  dem_saved s;
  int rc = host->state_read(host->ctx, "state", &s, sizeof s);
  if (rc)
    return rc;
  m->wake_time = s.wake_time;
  m->last_ke = s.last_ke;
  m->max_speed_seen = s.max_speed_seen;
  m->scratch.dt_prev = s.dt_prev;
  m->steps = s.steps;
  m->removed = s.removed;
  m->settled_count = s.settled_count;
  m->frozen_now = s.frozen_now;
  m->steps_since_freeze = s.steps_since_freeze;
  m->last_force_ratio = s.last_force_ratio;
  m->scratch.primed = s.primed;
  m->have_report = s.have_report;
  m->quiet_checks = s.quiet_checks;
  m->particle_steps = s.particle_steps;
  m->last = s.last;
  m->last_dt = s.last_dt;
  m->marks_version++; /* the frozen flags are the checkpoint's */
  if (!(m->freeze_depth > 0.0)) {
    /* a checkpoint of a run with freezing on holds its flags: with freezing
     * off nothing is frozen, and neither the output nor the metric may say
     * otherwise */
    int32_t *flags = host->field_int32(host->ctx, "dynamics.dem.frozen", 0);
    if (flags)
      memset(flags, 0, (size_t)host->particle_count(host->ctx) * sizeof *flags);
    m->frozen_now = 0;
  }
  m->coasting_steps = s.coasting_steps;
  /* a checkpoint without the closing bins: the next proposal pairs the
   * largest closing speed with the shortest time, as they were */
  m->have_closing = m->have_report && host->state_read(host->ctx, "closing", m->last_closing,
                                                       sizeof m->last_closing) == 0;
  int32_t *classes = host->field_int32(host->ctx, "dynamics.dem.rate_class", 0);
  size_t n = (size_t)host->particle_count(host->ctx);
  double rates[4];
  if (classes)
    memset(classes, 0, n * sizeof *classes);
  /* a checkpoint of a one-rate run has no classes: every row starts coarse,
   * as in a first step, and every pair counts as slow for the proposal */
  m->last_rates.slow_contact_speed = m->last.contact_speed;
  m->last_rates.slow_contacts = m->last.contacts;
  if (m->substeps > 1 && host->state_read(host->ctx, "rates", rates, sizeof rates) == 0) {
    m->scratch.dt_fine_prev = rates[0];
    m->fine_steps = rates[1];
    m->last_rates.slow_contact_speed = rates[2];
    m->last_rates.slow_contacts = (long long)rates[3];
    m->classes_known =
        classes && n > 0 &&
        host->state_read(host->ctx, "rate_classes", classes, n * sizeof *classes) == 0;
    for (int c = 0; c < 6 && m->classes_known; c++) {
      char key[32];
      snprintf(key, sizeof key, "rate_mean_motion.%d", c);
      double *mm = mean_motion_field(host, c);
      m->classes_known = mm && host->state_read(host->ctx, key, mm, n * sizeof *mm) == 0;
    }
    if (!m->classes_known && classes)
      memset(classes, 0, n * sizeof *classes);
  }
  return 0;
}

static int dem_finish(void *self, const slsdem_host *host) {
  dem_module *m = self;
  slsdem_host_ctx *ctx = host->ctx;
  host->metric_set(ctx, "steps", (double)m->steps, "1");
  host->metric_set(ctx, "particle_steps", m->particle_steps, "1");
  host->metric_set(ctx, "coasting_steps", m->coasting_steps, "1");
  if (m->substeps > 1)
    host->metric_set(ctx, "fine_steps", m->fine_steps, "1");
  if (m->coast_breaks > 0.0)
    host->metric_set(ctx, "coast_breaks", m->coast_breaks, "1");
  const sd_dem_owned *own = &m->scratch.owned;
  if (own->pair_seconds_mean > 0.0) /* threads owned rows in some step */
    host->metric_set(ctx, "thread_pair_balance", own->pair_seconds_slowest / own->pair_seconds_mean,
                     "1");
  if (own->finish_seconds_mean > 0.0)
    host->metric_set(ctx, "thread_finish_balance",
                     own->finish_seconds_slowest / own->finish_seconds_mean, "1");
  host->metric_set(ctx, "particles", (double)host->particle_count(ctx), "1");
  host->metric_set(ctx, "removed", (double)m->removed, "1");
  host->metric_set(ctx, "kinetic_energy_per_particle", m->last_ke, "J");
  host->metric_set(ctx, "max_speed", m->max_speed_seen, "m/s");
  host->metric_set(ctx, "frozen", (double)m->frozen_now, "1");
  host->metric_set(ctx, "settled_count", (double)m->settled_count, "1");
  if (m->model.blade)
    host->metric_set(ctx, "blade_x", m->model.blade_x, "m");
  const sd_dem_census *c = &m->census;
  if (c->samples > 0.0 && c->blocks > 0.0) {
    host->metric_set(ctx, "census_samples", c->samples, "1");
    host->metric_set(ctx, "census_gain_blocks", c->moving / c->blocks, "1");
    host->metric_set(ctx, "census_gain_ideal", c->moving / c->ideal, "1");
    if (c->blocks_full > 0.0)
      host->metric_set(ctx, "census_gain_blocks_full", c->moving_full / c->blocks_full, "1");
    host->metric_set(ctx, "census_level0_fraction", c->level0 / c->moving, "1");
    host->metric_set(ctx, "census_set_by_contact", c->by_contact / c->moving, "1");
    host->metric_set(ctx, "census_set_by_closing", c->by_closing / c->moving, "1");
    host->metric_set(ctx, "census_set_by_travel", c->by_travel / c->moving, "1");
    host->metric_set(ctx, "census_set_by_fall", c->by_fall / c->moving, "1");
  }
  return SLSDEM_OK;
}

static const slsdem_module_descriptor dem_descriptor = {
    .header = SLSDEM_ABI_HEADER_INIT(slsdem_module_descriptor),
    .name = "dynamics.dem",
    .version = "1.0.0",
    .summary = "granular dynamics: Hertz-Tsuji or linear contacts, friction, walls, gravity",
    .rate = SLSDEM_RATE_SUBCYCLE,
    .flags = SLSDEM_MODULE_ADAPTIVE_SUBSTEPS,
    .params = dem_params,
    .n_params = SLSDEM_COUNT(dem_params),
    .material_props = dem_material_props,
    .n_material_props = SLSDEM_COUNT(dem_material_props),
    .fields = dem_fields,
    .n_fields = SLSDEM_COUNT(dem_fields),
    .pair_fields = dem_pair_fields,
    .n_pair_fields = SLSDEM_COUNT(dem_pair_fields),
    .events = dem_events,
    .n_events = SLSDEM_COUNT(dem_events),
    .create = dem_create,
    .destroy = dem_destroy,
    .setup = dem_setup,
    .propose_dt = dem_propose_dt,
    .phase = {[SLSDEM_PHASE_MOTION] = dem_motion},
    .on_event = dem_event,
    .save = dem_save,
    .load = dem_load,
    .finish = dem_finish,
    .references = "Tsuji, Tanaka, Ishida 1992, Powder Technol. 71:239; Cundall, Strack 1979, "
                  "Geotechnique 29:47; Mindlin 1949, J. Appl. Mech. 16:259; Liu 2017, thesis "
                  "III-6, III-7",
};

SLSDEM_MODULE_DEFINE(dem_descriptor)
