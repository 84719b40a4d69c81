/* slsdem SDK — the host API table the core hands to every module instance.
 *
 * Modules never link against the core: everything they need comes through
 * this table (the SQLite/Redis way). The table is size-stamped and
 * append-only: a member is present when SLSDEM_HOST_HAS(host, member).
 *
 * Ownership and threads:
 *  - The table and ctx belong to the core; each module instance gets its own
 *    ctx. Do not keep the pointer past the run.
 *  - Views returned by field_* and pair_* are borrowed for the length of one
 *    hook. After add_particles or remove_particles, fetch them again.
 *  - Hooks run one at a time from the clock's thread. Host functions may be
 *    called only from that thread (never inside a module's OpenMP region),
 *    except field and pair views, which may be read and written by threads
 *    the hook starts on disjoint rows.
 *  - Local row order changes at neighbour rebuilds: never keep a row index
 *    across hooks; key lasting state by global id (the "id" field) or keep it
 *    in a registered field or pair field.
 */
#ifndef SLSDEM_HOST_H
#define SLSDEM_HOST_H

#include "specs.h"

typedef struct slsdem_host_ctx slsdem_host_ctx; /* opaque, the core's */

/* Boundary kind of one side of the domain. */
typedef enum slsdem_boundary {
  SLSDEM_BOUNDARY_PERIODIC = 0,
  SLSDEM_BOUNDARY_WALL = 1, /* a plane the dynamics treats as a wall */
  SLSDEM_BOUNDARY_OPEN = 2  /* particles leaving are removed and counted */
} slsdem_boundary;

typedef struct slsdem_scene {
  double lo[3], hi[3];
  slsdem_boundary boundary[3]; /* per axis x, y, z; periodic pairs both sides */
  double ambient_temperature;  /* K: gas and surroundings */
  double gravity[3];           /* m/s^2 */
  uint64_t seed;               /* run seed (run.seed) */
} slsdem_scene;

/* A contact-list entry: two local rows, i < j in global id order is NOT
 * promised; each unordered pair appears once. */
typedef struct slsdem_pair {
  slsdem_index i, j;
} slsdem_pair;

/* The laser as the scan path gives it at a time. */
typedef struct slsdem_beam {
  int on;            /* 0 when off or between vectors */
  double x, y;       /* beam centre on the bed plane, m */
  double power;      /* W, 0 when off */
  double w;          /* 1/e^2 intensity radius, m */
  double vx, vy;     /* beam velocity, m/s */
  double wavelength; /* m, 0 if not given */
} slsdem_beam;

/* A layer of the process (process.layers). */
typedef struct slsdem_layer {
  double time;        /* s: when it is deposited */
  double thickness;   /* m, 0 if given by count */
  int64_t count;      /* particles, 0 if given by thickness */
  int32_t material;   /* material index */
  double temperature; /* K: temperature of the new powder */
} slsdem_layer;

/* A scheduled or raised event, delivered to modules subscribed by name. */
typedef struct slsdem_event {
  const char *name; /* "layer.deposit", "laser.segment", "bed.settled", ... */
  double time;      /* s */
  int64_t index;    /* layer number, scan-vector number, ... or -1 */
} slsdem_event;

/* One macro step (or sub-step) as a hook sees it. */
typedef struct slsdem_step {
  double t;     /* s: time at the start of this (sub)step */
  double dt;    /* s: length of this (sub)step */
  int64_t step; /* macro step number */
  int substep;  /* 0 .. nsub-1 */
  int nsub;     /* sub-steps in this macro step for this module */
  int phase;    /* slsdem_phase */
} slsdem_step;

enum slsdem_log_level { SLSDEM_LOG_DEBUG = 0, SLSDEM_LOG_INFO = 1, SLSDEM_LOG_WARN = 2 };

typedef struct slsdem_host {
  uint32_t size;      /* sizeof(slsdem_host) as the core built it */
  uint32_t abi_minor; /* the core's SLSDEM_ABI_MINOR */
  slsdem_host_ctx *ctx;

  /* --- parameters of this instance (validated, defaults filled) --- */
  double (*param_real)(slsdem_host_ctx *ctx, const char *name);
  int64_t (*param_int)(slsdem_host_ctx *ctx, const char *name);
  int (*param_bool)(slsdem_host_ctx *ctx, const char *name);
  /* STRING and CHOICE; owned by the core, valid for the run. */
  const char *(*param_string)(slsdem_host_ctx *ctx, const char *name);
  /* 1 if the pipeline set it explicitly, 0 if it is the default. */
  int (*param_given)(slsdem_host_ctx *ctx, const char *name);

  /* --- scene, materials, process --- */
  const slsdem_scene *(*scene)(slsdem_host_ctx *ctx);
  int32_t (*material_count)(slsdem_host_ctx *ctx);
  const char *(*material_name)(slsdem_host_ctx *ctx, int32_t material);
  /* Resolved value of a property the module declared in material_props
   * (defaults applied). Returns NaN for an undeclared name. */
  double (*material_real)(slsdem_host_ctx *ctx, int32_t material, const char *property);
  /* Beam state at time t (laser off when no scan path is given). */
  void (*beam)(slsdem_host_ctx *ctx, double t, slsdem_beam *out);
  int64_t (*layer_count)(slsdem_host_ctx *ctx);
  int (*layer)(slsdem_host_ctx *ctx, int64_t k, slsdem_layer *out);

  /* --- particles (structure of arrays) --- */
  slsdem_index (*particle_count)(slsdem_host_ctx *ctx);
  /* View of component c of a declared field; NULL if the module did not
   * declare it or the field does not exist (READ_OPTIONAL). */
  slsdem_real *(*field_real)(slsdem_host_ctx *ctx, const char *name, int c);
  int32_t *(*field_int32)(slsdem_host_ctx *ctx, const char *name, int c);
  int64_t *(*field_int64)(slsdem_host_ctx *ctx, const char *name, int c);
  /* Append n particles; positions interleaved xyz. New rows get every
   * field's initial value, except temperature: the layer's temperature while
   * a layer.deposit event is delivered, the bed's initial temperature
   * otherwise. Ids are assigned by the core. *first receives the first new
   * row. Invalidates views. */
  int (*add_particles)(slsdem_host_ctx *ctx, slsdem_index n, const double *xyz,
                       const double *radius, const int32_t *material, slsdem_index *first);
  /* Remove rows at the end of the hook; counted under reason in the summary.
   * Invalidates views after the hook. */
  int (*remove_particles)(slsdem_host_ctx *ctx, slsdem_index n, const slsdem_index *rows,
                          const char *reason);

  /* --- contacts (shared neighbour list) --- */
  /* Pairs whose surfaces are closer than the requested reach plus the skin.
   * The list is valid for one hook. The pairs that overlapped at the last
   * rebuild come first: a contact loop's test then goes the same way for
   * long runs (a hint for speed; the order is not otherwise promised). */
  const slsdem_pair *(*pairs)(slsdem_host_ctx *ctx, slsdem_index *n);
  /* View of a declared pair field, aligned with pairs(). Values follow the
   * pair of global ids across rebuilds. */
  slsdem_real *(*pair_real)(slsdem_host_ctx *ctx, const char *name, int c);
  /* Ask for pairs up to this surface gap (m); call from create. */
  void (*request_reach)(slsdem_host_ctx *ctx, double gap);
  /* Minimum-image vector from row i to row j. */
  void (*separation)(slsdem_host_ctx *ctx, slsdem_index i, slsdem_index j, double d[3]);

  /* --- clock --- */
  double (*time)(slsdem_host_ctx *ctx);
  /* Dormancy: an inactive module's hooks are skipped and it does not limit
   * the step; it still receives its events. */
  void (*set_active)(slsdem_host_ctx *ctx, int active);
  /* Schedule an event at absolute time t (>= now); the step lands on it. */
  int (*schedule_event)(slsdem_host_ctx *ctx, const char *name, double t, int64_t index);
  /* Raise an event now; delivered before the next macro step. */
  int (*raise_event)(slsdem_host_ctx *ctx, const char *name, int64_t index);

  /* --- reporting --- */
  /* Add to an energy-ledger term (J), with its variance (J^2, 0 if exact).
   * Terms are prefixed with the module name in the summary. */
  void (*ledger_add)(slsdem_host_ctx *ctx, const char *term, double joules, double variance);
  /* Set a named scalar metric (summary and output). */
  void (*metric_set)(slsdem_host_ctx *ctx, const char *name, double value, const char *unit);
  /* Append a time-series sample at the current time. */
  void (*series_add)(slsdem_host_ctx *ctx, const char *name, double value, const char *unit);
  /* Explain an error before returning its code: message, detail, hint
   * (detail and hint may be NULL). The core prefixes module, phase, step and
   * time. */
  void (*report)(slsdem_host_ctx *ctx, int code, const char *message, const char *detail,
                 const char *hint);
  void (*log)(slsdem_host_ctx *ctx, int level, const char *message);

  /* --- checkpoint (valid only inside save / load) --- */
  int (*state_write)(slsdem_host_ctx *ctx, const char *key, const void *data, size_t bytes);
  /* Reads exactly bytes; > 0 if the key is absent or its size differs. */
  int (*state_read)(slsdem_host_ctx *ctx, const char *key, void *data, size_t bytes);

  /* --- ABI 1.1 --- */
  /* Threads a hook may use for its own parallel loops (run.threads, or the
   * machine's cores when 0). */
  int (*thread_count)(slsdem_host_ctx *ctx);

  /* --- ABI 1.3 --- */
  /* Builds of the shared neighbour list so far, and its skin (m; skin may be
   * NULL). The clock rebuilds before any particle can have moved skin / 2
   * from where it was at the last build (it checks before every sub-step of a
   * module that moves particles), so a pair not listed cannot touch before
   * the count changes, and rows keep their order until it does. State derived
   * from the list may be kept, keyed on this count. */
  int64_t (*neighbour_builds)(slsdem_host_ctx *ctx, double *skin);

  /* --- ABI 1.4 --- */
  /* From a hook of a module that writes positions: in this hook no particle's
   * centre moved by more than distance (m, minimum image), and no radius
   * changed (a later call replaces the value). The clock adds these bounds up
   * and skips the neighbour list's check of every row while their sum proves
   * no row can have moved skin / 2; a hook of such a module that does not
   * call it makes the next check read the rows, as before 1.4. */
  void (*moved_at_most)(slsdem_host_ctx *ctx, double distance);

  /* Append new members here only, and bump SLSDEM_ABI_MINOR. */
} slsdem_host;

#define SLSDEM_HOST_HAS(host, member)                                                              \
  ((host)->size >= offsetof(slsdem_host, member) + sizeof((host)->member) && (host)->member != NULL)

/* Minimum-image helper for periodic axes (no host call in a hot loop). */
static inline double slsdem_min_image(double d, double length, int periodic) {
  if (periodic) {
    if (d > 0.5 * length)
      d -= length;
    else if (d < -0.5 * length)
      d += length;
  }
  return d;
}

#endif
