/* The simulation: the particle and pair stores, the neighbour list, the
 * module instances and the event clock that drives them.
 *
 * One macro step runs, in this fixed order (docs/abi.md has the diagram):
 *   1. due events: scheduled and raised events at the current time, in time
 *      then scheduling order; the core handles output/checkpoint/end, modules
 *      get those they subscribed to;
 *   2. step selection: the smallest of dt_max, the time to the next event,
 *      the proposals of active MACRO modules and the remaining budget of
 *      active SLOW modules;
 *   3. neighbour update (rebuild when some particle moved more than skin/2);
 *   4. phases MOTION, HEAT_SOURCES, HEAT_FLUXES, TEMPERATURE, SINTERING,
 *      DIAGNOSTICS: the hooks of active modules in pipeline order; SUBCYCLE
 *      modules run ceil(dt/proposal) equal sub-steps, with a neighbour check
 *      between sub-steps when they write positions; SLOW modules run when
 *      their budget is used up, with the elapsed time;
 *   5. finiteness check of the fields written in the step;
 *   6. time advances; it lands exactly on the next event's time.
 * A hook returning > 0 restores the state saved before the step, halves dt
 * and retries (run.max_retries times at most); < 0 stops the run.
 */
#ifndef SD_SIM_H
#define SD_SIM_H

#include "diag.h"
#include "loader.h"
#include "pairs.h"
#include "particles.h"
#include "pipeline.h"
#include <slsdem/module.h>

typedef struct sd_sim sd_sim;
typedef struct sd_instance sd_instance;

struct slsdem_host_ctx {
  sd_sim *sim;
  sd_instance *inst;
  int in_state_io; /* 1 inside save/load */
};

typedef struct sd_ledger_term {
  char *name; /* "module.term" */
  double value, variance;
} sd_ledger_term;

typedef struct sd_metric {
  char *name, *unit;
  double value;
} sd_metric;

typedef struct sd_series_sample {
  char *name, *unit;
  double time, value;
} sd_series_sample;

typedef struct sd_removal_count {
  char *reason;
  int64_t count;
} sd_removal_count;

struct sd_instance {
  const slsdem_module_descriptor *desc;
  const sd_module_cfg *cfg;
  slsdem_host host;
  struct slsdem_host_ctx ctx;
  void *self;
  int created;
  int active;
  double slow_budget, slow_elapsed; /* SLOW: proposal and time since last run */
  int writes_position, writes_radius;
  /* moved_at_most in the hook running now (writes_position modules) */
  double moved_bound;
  int moved_reported;
  /* statistics */
  double wall_phase[SLSDEM_PHASE_COUNT];
  double wall_other; /* propose, events, setup */
  int64_t calls, substeps;
  double min_proposal, max_subdt_over_proposal; /* for the clock tests */
};

typedef struct sd_event {
  double time;
  uint64_t seq;
  char *name;
  int64_t index;
} sd_event;

typedef struct sd_blob_mem {
  char *owner, *key;
  void *data;
  size_t bytes;
} sd_blob_mem;

struct sd_sim {
  const sd_pipeline *pipe;
  sd_loader *loader;
  sd_particles particles;
  sd_pairs pairs;
  sd_neighbour nb;
  sd_instance *inst;
  size_t n_inst;

  double t;
  int64_t step;
  uint64_t event_seq;
  sd_event *events; /* binary heap on (time, seq) */
  size_t n_events, cap_events;
  sd_event *raised; /* raised during a hook, delivered next */
  size_t n_raised, cap_raised;

  sd_ledger_term *ledger;
  size_t n_ledger;
  sd_metric *metrics;
  size_t n_metrics;
  sd_series_sample *series; /* samples not yet written */
  size_t n_series;
  sd_removal_count *removals;
  size_t n_removals;
  unsigned char *remove_mask; /* rows to remove after the current hook */
  int pending_removal;

  /* checkpoint / state I/O */
  sd_blob_mem *blobs;
  size_t n_blobs;

  /* diagnostics */
  sd_diag *diag;
  int64_t retries, neighbour_builds, rejected_steps;
  double wall_neighbour, wall_output, wall_total;
  double last_dt;
  double t_end_step;     /* time at the end of the step being computed (series samples) */
  int current_phase;     /* -1 outside phases */
  const char *stage;     /* lifecycle stage outside phases: "create", "setup", "event", ... */
  int64_t current_layer; /* layer being deposited during its layer.deposit event, else -1 */
  int finished;
  int quiet;
  int interrupted; /* set by a signal handler: stop at the next step */

  void *snapshot; /* state saved before a step that may be retried (sim.c) */

  /* output: the sim knows nothing of file formats; the caller wires them */
  const struct sd_sim_io *io;
  void *io_user;
};

/* Output callbacks (sim_io.c wires the HDF5 writer). Each returns 0 or < 0
 * after writing a message into s->diag. Any may be NULL. */
typedef struct sd_sim_io {
  int (*frame)(sd_sim *s, void *user);      /* "output" event: write a frame now */
  int (*series)(sd_sim *s, void *user);     /* flush s->series samples */
  int (*checkpoint)(sd_sim *s, void *user); /* "checkpoint" event */
} sd_sim_io;

/* Builds the simulation from a validated pipeline: registers every declared
 * field, loads the bed, creates the module instances and runs setup.
 * Returns 0, or < 0 with messages in diag. */
int sd_sim_init(sd_sim *s, const sd_pipeline *pipe, sd_loader *loader, sd_diag *diag);
/* Advances until end_time (or until *interrupted). 0 on success. */
int sd_sim_run(sd_sim *s);
/* One macro step; sets s->finished at the end time. */
int sd_sim_step(sd_sim *s);
/* Runs the modules' finish hooks (final metrics) after the last step. */
int sd_sim_finish(sd_sim *s);
void sd_sim_free(sd_sim *s);

sd_instance *sd_sim_instance(sd_sim *s, const char *name);
const sd_ledger_term *sd_sim_ledger(const sd_sim *s, const char *name);

/* State as blobs (clock + module state), used by checkpoints and retries. */
int sd_sim_save_state(sd_sim *s);
int sd_sim_load_state(sd_sim *s);

#endif
