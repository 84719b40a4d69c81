/* slsdem SDK — the module descriptor, phases and lifecycle.
 *
 * A module is a shared object exporting exactly one function,
 * slsdem_module_entry, that returns a pointer to a static const descriptor.
 * The function allocates nothing and runs nothing (PostgreSQL's magic block):
 * the core calls it to validate pipelines before any module code runs.
 * SLSDEM_MODULE_DEFINE writes it.
 *
 * Lifecycle, in order, every member optional (NULL):
 *   create     once per instance, after validation; read parameters here.
 *   setup      once, after fields are allocated and the initial bed exists.
 *   propose_dt before each macro step while active: the largest step the
 *              module can stand now (INFINITY: no limit).
 *   phase[p]   the hooks, in the fixed phase order below.
 *   on_event   for each subscribed event, at its exact time.
 *   save/load  module-global state for checkpoints (fields and pair fields
 *              are checkpointed by the core).
 *   finish     once at the end of a completed run (final metrics).
 *   destroy    once per instance, always, even after a failed create.
 * Return codes: errors.h (0 ok, > 0 recoverable, < 0 fatal).
 */
#ifndef SLSDEM_MODULE_H
#define SLSDEM_MODULE_H

#include "errors.h"
#include "host.h"

/* The fixed phase order of one macro step (docs/abi.md has the diagram):
 *   due events -> neighbour update (core) -> MOTION -> HEAT_SOURCES ->
 *   HEAT_FLUXES -> TEMPERATURE -> SINTERING -> DIAGNOSTICS -> output (core) */
typedef enum slsdem_phase {
  SLSDEM_PHASE_MOTION = 0,   /* contact forces and integration of motion */
  SLSDEM_PHASE_HEAT_SOURCES, /* laser power into heat_source */
  SLSDEM_PHASE_HEAT_FLUXES,  /* conduction and surface losses */
  SLSDEM_PHASE_TEMPERATURE,  /* temperature / enthalpy update */
  SLSDEM_PHASE_SINTERING,    /* neck growth, densification */
  SLSDEM_PHASE_DIAGNOSTICS,  /* metrics, time series */
  SLSDEM_PHASE_COUNT
} slsdem_phase;

/* How the clock advances a module. */
typedef enum slsdem_rate {
  /* Limits the macro step to its proposal; runs once per macro step. */
  SLSDEM_RATE_MACRO = 0,
  /* Runs ceil(macro dt / proposal) equal sub-steps inside each macro step
   * (fast physics: contacts). Does not limit the macro step. */
  SLSDEM_RATE_SUBCYCLE = 1,
  /* Runs when its proposal is used up, with the elapsed time since its last
   * run as dt (slow physics). The macro step is cut so that dt never exceeds
   * the proposal. */
  SLSDEM_RATE_SLOW = 2
} slsdem_rate;

enum slsdem_module_flags {
  /* Some hook may return > 0: the core snapshots the state before each macro
   * step so the step can be retried with a smaller dt. */
  SLSDEM_MODULE_MAY_RETRY = 1u << 0,
  /* Starts inactive (dormant) until it calls set_active(1), e.g. on an event. */
  SLSDEM_MODULE_START_DORMANT = 1u << 1,
  /* (ABI 1.2) A SUBCYCLE module whose propose_dt is asked again before each
   * sub-step: the sub-steps of a macro step then follow the state (a contact
   * step that grows while grains fly free and shrinks as they land). Each
   * proposal must be cheap (O(1)): it is called once per sub-step. */
  SLSDEM_MODULE_ADAPTIVE_SUBSTEPS = 1u << 2
};

typedef int (*slsdem_phase_fn)(void *self, const slsdem_host *host, const slsdem_step *step);

typedef struct slsdem_module_descriptor {
  slsdem_abi_header header; /* frozen, first: see types.h */

  const char *name;    /* "family.variant"; the file must be name + ".so" */
  const char *version; /* the module's own version, "1.2.0" */
  const char *summary; /* one line */
  slsdem_rate rate;
  unsigned flags; /* slsdem_module_flags */

  const slsdem_param_spec *params;
  size_t n_params;
  const slsdem_param_spec *material_props; /* properties read per material */
  size_t n_material_props;
  const slsdem_field_spec *fields; /* particle fields */
  size_t n_fields;
  const slsdem_field_spec *pair_fields; /* per-contact fields */
  size_t n_pair_fields;
  const char *const *events; /* event names it subscribes to */
  size_t n_events;

  int (*create)(const slsdem_host *host, void **self);
  void (*destroy)(void *self);
  int (*setup)(void *self, const slsdem_host *host);
  double (*propose_dt)(void *self, const slsdem_host *host, double t);
  slsdem_phase_fn phase[SLSDEM_PHASE_COUNT];
  int (*on_event)(void *self, const slsdem_host *host, const slsdem_event *event);
  int (*save)(void *self, const slsdem_host *host);
  int (*load)(void *self, const slsdem_host *host);
  int (*finish)(void *self, const slsdem_host *host);

  /* ABI 1.1: literature the model follows, printed by `slsdem modules NAME`
   * ("Author Year, Journal; ..."). */
  const char *references;

  /* Append new members here only, and bump SLSDEM_ABI_MINOR. */
} slsdem_module_descriptor;

typedef const slsdem_module_descriptor *(*slsdem_entry_fn)(void);

#if defined(__GNUC__)
#define SLSDEM_EXPORT __attribute__((visibility("default")))
#else
#define SLSDEM_EXPORT
#endif

/* Defines the module's one exported function. Usage, at file scope:
 *   static const slsdem_module_descriptor my_module = {
 *     .header = SLSDEM_ABI_HEADER_INIT(slsdem_module_descriptor),
 *     .name = "conduction.contact", ... };
 *   SLSDEM_MODULE_DEFINE(my_module)
 */
#define SLSDEM_MODULE_DEFINE(descriptor)                                                           \
  SLSDEM_EXPORT const slsdem_module_descriptor *slsdem_module_entry(void);                         \
  SLSDEM_EXPORT const slsdem_module_descriptor *slsdem_module_entry(void) { return &(descriptor); }

#endif
