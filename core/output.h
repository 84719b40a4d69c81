/* Simulation output: one HDF5 file with frames of chosen particle fields at
 * chosen times, time series, scalar metrics and the run's metadata, plus an
 * XDMF sidecar so ParaView opens the frames directly. Layout: docs/output.md.
 *
 * Crash safety: the file is written as path + ".partial" and flushed after
 * every frame, each flush committed atomically by the twin file driver
 * (twin_file_driver.h), so a run killed at any moment leaves a readable
 * partial file holding every completed frame; only sd_output_close
 * (completed = 1) renames it to path.
 * The XDMF sidecar is rewritten atomically after every frame and always names
 * the HDF5 file that exists (the partial one during the run).
 *
 * Ownership: sd_output_open copies everything it keeps from meta; the
 * particle data handed to sd_output_frame is only read during the call.
 * Threads: one sd_output is used from one thread at a time. HDF5's automatic
 * error printing is switched off (errors come back through sd_diag, naming
 * the file and what failed).
 */
#ifndef SD_OUTPUT_H
#define SD_OUTPUT_H

#include "diag.h"
#include "particles.h"
#include <stddef.h>
#include <stdint.h>

/* What the run was: stored under /meta. Any pointer may be NULL (stored as
 * empty strings / empty tables). */
typedef struct sd_output_meta {
  const char *pipeline_path;  /* the YAML file as given */
  const char *pipeline_text;  /* its full text (after includes, if the caller has it) */
  const char *slsdem_version; /* SLSDEM_VERSION */
  unsigned abi_major, abi_minor;
  uint64_t seed;
  size_t n_modules;
  const char *const *module_names, *const *module_versions;
  size_t n_params;
  const char *const *param_keys;   /* "conduction.contact.integrator" */
  const char *const *param_values; /* as text */
  const char *const *param_units;  /* "" when dimensionless or not a number */
} sd_output_meta;

typedef struct sd_output sd_output;

/* Creates path + ".partial" (removing a stale file at path, so path exists
 * only once this run completes) and writes /meta. xdmf != 0 also writes the
 * sidecar: path with ".h5" replaced by ".xdmf2", or path + ".xdmf2"
 * (the extension that makes ParaView open it with its XDMF 2 reader).
 * 0, or an SLSDEM_ERR_* code with an error in diag (*out is then NULL). */
int sd_output_open(sd_output **out, const char *path, const sd_output_meta *meta, int xdmf,
                   sd_diag *diag);

/* Writes frame number k (0, 1, ...) at /frames/%06d: id, position, radius
 * always, then the named fields (duplicates and the always-written ones are
 * skipped), one dataset per component. Flushes the file and rewrites the
 * XDMF. An unknown name or a field without SLSDEM_FIELD_OUTPUT is an error
 * that writes nothing. */
int sd_output_frame(sd_output *o, double time, int64_t step, const sd_field_set *particles,
                    const char *const *field_names, size_t n_field_names, sd_diag *diag);

/* Appends (time, value) to the series /series/<name> (created on first use
 * with its unit; later calls must not change the unit). Buffered in memory
 * and written at every frame and at close. Returns 0 or an SLSDEM_ERR_* code;
 * the message reaches the diag of the next sd_output_frame or sd_output_close. */
int sd_output_series(sd_output *o, const char *name, const char *unit, double time, double value);

/* Sets the scalar /metrics/<name> (a later call overwrites the value).
 * Errors as for sd_output_series. */
int sd_output_metric(sd_output *o, const char *name, const char *unit, double value);

/* Writes what is buffered, marks /meta completed = 1 when completed, closes
 * and frees o. completed = 1 renames the file to path (after fsync) and points
 * the XDMF at it; completed = 0 leaves the cleanly closed file at
 * path + ".partial" (a run that stopped early). 0 or an SLSDEM_ERR_* code
 * with an error in diag (o is freed in every case). NULL o is a no-op. */
int sd_output_close(sd_output *o, int completed, sd_diag *diag);

/* For a fatal error: closes, removes the partial file and the XDMF sidecar,
 * frees o. Leaves no file at path. NULL o is a no-op. */
void sd_output_abort(sd_output *o);

/* Paths in use (borrowed from o). */
const char *sd_output_partial_path(const sd_output *o);
const char *sd_output_xdmf_path(const sd_output *o); /* NULL when no sidecar */

/* Number of HDF5 objects (files, groups, datasets, types, attributes) the
 * output holds open, counted with H5Fget_obj_count; for leak tests. */
long sd_output_open_object_count(const sd_output *o);

/* Name of the dataset of component c of a field with the given component
 * count: "radius" for a scalar, "position_x" / "_y" / "_z" for vectors.
 * Writes at most len bytes; returns 0 or -1 when it does not fit. */
int sd_output_component_name(char *buf, size_t len, const char *field, int components, int c);

#endif
