/* Files of a run: HDF5 output, checkpoints, restart, JSON summary. */
#include "sim_io.h"

#include "checkpoint.h"
#include "host_impl.h"
#include "json.h"
#include "output.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct sd_run_output {
  sd_output *out;
  sd_sim_io io;
  double last_frame_time;
  int frames;
};

static const char *param_unit(const slsdem_module_descriptor *d, const char *name) {
  for (size_t k = 0; k < d->n_params; k++)
    if (strcmp(d->params[k].name, name) == 0)
      return d->params[k].unit ? d->params[k].unit : "";
  return "";
}

static int write_frame(sd_sim *s, void *user) {
  sd_run_output *ro = user;
  if (!ro->out)
    return 0;
  if (ro->frames > 0 && ro->last_frame_time == s->t)
    return 0; /* two frame events at one time write one frame */
  const sd_output_cfg *o = &s->pipe->output;
  int rc = sd_output_frame(ro->out, s->t, s->step, &s->particles.set,
                           (const char *const *)o->frame_fields, o->n_frame_fields, s->diag);
  ro->last_frame_time = s->t;
  ro->frames++;
  return rc;
}

static int write_series(sd_sim *s, void *user) {
  sd_run_output *ro = user;
  if (!ro->out)
    return 0;
  for (size_t k = 0; k < s->n_series; k++) {
    int rc = sd_output_series(ro->out, s->series[k].name, s->series[k].unit, s->series[k].time,
                              s->series[k].value);
    if (rc)
      return rc;
  }
  return 0;
}

static int write_checkpoint(sd_sim *s, void *user) {
  (void)user;
  const char *path = s->pipe->output.checkpoint_file;
  if (!path)
    return 0;
  /* Rebuild first: a restart rebuilds from the same state, so both runs
   * continue from the same neighbour list (bit-for-bit restarts). */
  int rc = sd_neighbour_build(&s->nb, &s->particles, &s->pipe->scene, &s->pairs);
  if (rc)
    return rc;
  s->neighbour_builds++;
  if ((rc = sd_sim_save_state(s)) != 0)
    return rc;
  sd_blob *b = calloc(s->n_blobs ? s->n_blobs : 1, sizeof *b);
  if (!b)
    return SLSDEM_ERR_NOMEM;
  for (size_t k = 0; k < s->n_blobs; k++) {
    b[k].owner = s->blobs[k].owner;
    b[k].key = s->blobs[k].key;
    b[k].data = s->blobs[k].data;
    b[k].bytes = s->blobs[k].bytes;
  }
  rc = sd_checkpoint_write(path, s->t, s->step, s->particles.next_id, &s->particles.set, &s->pairs,
                           b, s->n_blobs, s->diag);
  free(b);
  return rc;
}

int sd_run_output_open(sd_run_output **ro_out, sd_sim *s, const char *const *overrides,
                       size_t n_overrides, sd_diag *diag) {
  (void)overrides;
  (void)n_overrides;
  sd_run_output *ro = calloc(1, sizeof *ro);
  if (!ro)
    return SLSDEM_ERR_NOMEM;
  ro->io.frame = write_frame;
  ro->io.series = write_series;
  ro->io.checkpoint = write_checkpoint;
  const sd_pipeline *p = s->pipe;
  if (p->output.file) {
    size_t nm = p->n_modules, np = 0;
    for (size_t k = 0; k < nm; k++)
      np += p->modules[k].n_params;
    const char **names = calloc(nm + 1, sizeof *names), **versions = calloc(nm + 1, sizeof *names);
    const char **keys = calloc(np + 1, sizeof *keys), **values = calloc(np + 1, sizeof *keys);
    const char **units = calloc(np + 1, sizeof *keys);
    char **owned = calloc(np + 1, sizeof *owned);
    int rc = SLSDEM_ERR_NOMEM;
    if (names && versions && keys && values && units && owned) {
      size_t j = 0;
      for (size_t k = 0; k < nm; k++) {
        const sd_module_cfg *m = &p->modules[k];
        names[k] = m->name;
        versions[k] = m->desc->version ? m->desc->version : "";
        for (size_t q = 0; q < m->n_params; q++, j++) {
          size_t len = strlen(m->name) + strlen(m->params[q].name) + 2;
          owned[j] = malloc(len);
          if (owned[j])
            snprintf(owned[j], len, "%s.%s", m->name, m->params[q].name);
          keys[j] = owned[j] ? owned[j] : "";
          values[j] = m->params[q].text ? m->params[q].text : "";
          units[j] = param_unit(m->desc, m->params[q].name);
        }
      }
      sd_output_meta meta = {
          p->path,     p->text, SLSDEM_VERSION, SLSDEM_ABI_MAJOR, SLSDEM_ABI_MINOR,
          p->run.seed, nm,      names,          versions,         np,
          keys,        values,  units};
      rc = sd_output_open(&ro->out, p->output.file, &meta, p->output.xdmf, diag);
    }
    for (size_t k = 0; owned && k < np; k++)
      free(owned[k]);
    free(owned);
    free(names);
    free(versions);
    free(keys);
    free(values);
    free(units);
    if (rc) {
      free(ro);
      return rc;
    }
  }
  s->io = &ro->io;
  s->io_user = ro;
  *ro_out = ro;
  return 0;
}

int sd_run_output_finish(sd_run_output *ro, sd_sim *s, int status, sd_diag *diag) {
  if (!ro)
    return 0;
  int rc = 0;
  if (ro->out && status == 0) {
    rc = write_frame(s, ro);
    for (size_t k = 0; rc == 0 && k < s->n_metrics; k++)
      rc = sd_output_metric(ro->out, s->metrics[k].name, s->metrics[k].unit, s->metrics[k].value);
    for (size_t k = 0; rc == 0 && k < s->n_ledger; k++) {
      char name[300];
      snprintf(name, sizeof name, "ledger.%s", s->ledger[k].name);
      rc = sd_output_metric(ro->out, name, "J", s->ledger[k].value);
    }
  }
  int rc2 = ro->out ? sd_output_close(ro->out, status == 0 && rc == 0, diag) : 0;
  s->io = NULL;
  s->io_user = NULL;
  free(ro);
  return rc ? rc : rc2;
}

int sd_sim_restart(sd_sim *s, const char *path, sd_diag *diag) {
  double t;
  int64_t step, next_id;
  sd_blob *b = NULL;
  size_t nb = 0;
  int rc =
      sd_checkpoint_read(path, &t, &step, &next_id, &s->particles.set, &s->pairs, &b, &nb, diag);
  if (rc)
    return rc;
  s->particles.next_id = next_id;
  for (size_t k = 0; k < s->n_blobs; k++) {
    free(s->blobs[k].owner);
    free(s->blobs[k].key);
    free(s->blobs[k].data);
  }
  free(s->blobs);
  s->blobs = NULL;
  s->n_blobs = 0;
  for (size_t k = 0; rc == 0 && k < nb; k++)
    rc = sd_sim_blob_put(s, b[k].owner, b[k].key, b[k].data, b[k].bytes);
  sd_blobs_free(b, nb);
  if (rc == 0)
    rc = sd_sim_load_state(s);
  if (rc == 0) {
    /* the local pair rows come from the gid keys: rebuild, carrying values */
    rc = sd_neighbour_build(&s->nb, &s->particles, &s->pipe->scene, &s->pairs);
    s->neighbour_builds++;
  }
  if (rc == 0 && (s->t != t || s->step != step))
    rc = SLSDEM_ERR_INVALID;
  if (rc) {
    sd_mark m = {path, 0, 0};
    sd_diag_error(diag, m, NULL, "restart from a checkpoint written by the same pipeline",
                  "cannot restore the state from this checkpoint (%s)", slsdem_status_name(rc));
  }
  return rc;
}

int sd_summary_write(const sd_sim *s, const char *path, int status, sd_diag *diag) {
  sd_json *j = sd_json_new();
  if (!j)
    return SLSDEM_ERR_NOMEM;
  sd_json_begin_object(j);
  sd_json_key(j, "slsdem_version");
  sd_json_string(j, SLSDEM_VERSION);
  sd_json_key(j, "pipeline");
  sd_json_string(j, s->pipe->path);
  sd_json_key(j, "status");
  sd_json_string(j, status == 0 ? "completed" : s->interrupted ? "interrupted" : "failed");
  sd_json_key(j, "seed");
  sd_json_uint(j, s->pipe->run.seed);
  sd_json_key(j, "time");
  sd_json_double(j, s->t);
  sd_json_key(j, "steps");
  sd_json_int(j, s->step);
  sd_json_key(j, "rejected_steps");
  sd_json_int(j, s->rejected_steps);
  sd_json_key(j, "particles");
  sd_json_int(j, (int64_t)s->particles.set.n);
  sd_json_key(j, "neighbour_builds");
  sd_json_int(j, s->neighbour_builds);
  sd_json_key(j, "neighbour_checks");
  sd_json_begin_object(j);
  sd_json_key(j, "scanned");
  sd_json_int(j, s->nb.checks_scanned);
  sd_json_key(j, "skipped");
  sd_json_int(j, s->nb.checks_skipped);
  sd_json_end_object(j);
  sd_json_key(j, "wall_time");
  sd_json_begin_object(j);
  sd_json_key(j, "total");
  sd_json_double(j, s->wall_total);
  sd_json_key(j, "neighbour");
  sd_json_double(j, s->wall_neighbour);
  sd_json_key(j, "output");
  sd_json_double(j, s->wall_output);
  sd_json_end_object(j);
  sd_json_key(j, "modules");
  sd_json_begin_object(j);
  for (size_t k = 0; k < s->n_inst; k++) {
    const sd_instance *in = &s->inst[k];
    sd_json_key(j, in->desc->name);
    sd_json_begin_object(j);
    sd_json_key(j, "version");
    sd_json_string(j, in->desc->version);
    sd_json_key(j, "calls");
    sd_json_int(j, in->calls);
    sd_json_key(j, "substeps");
    sd_json_int(j, in->substeps);
    sd_json_key(j, "smallest_proposal");
    sd_json_double(j, in->min_proposal);
    sd_json_key(j, "wall_time");
    sd_json_begin_object(j);
    double total = in->wall_other;
    for (int p = 0; p < SLSDEM_PHASE_COUNT; p++) {
      if (!in->desc->phase[p])
        continue;
      sd_json_key(j, sd_phase_name(p));
      sd_json_double(j, in->wall_phase[p]);
      total += in->wall_phase[p];
    }
    sd_json_key(j, "other");
    sd_json_double(j, in->wall_other);
    sd_json_key(j, "total");
    sd_json_double(j, total);
    sd_json_end_object(j);
    sd_json_end_object(j);
  }
  sd_json_end_object(j);
  sd_json_key(j, "ledger");
  sd_json_begin_object(j);
  for (size_t k = 0; k < s->n_ledger; k++) {
    sd_json_key(j, s->ledger[k].name);
    sd_json_begin_object(j);
    sd_json_key(j, "joules");
    sd_json_double(j, s->ledger[k].value);
    sd_json_key(j, "standard_error");
    sd_json_double(j, sqrt(s->ledger[k].variance));
    sd_json_end_object(j);
  }
  sd_json_end_object(j);
  sd_json_key(j, "metrics");
  sd_json_begin_object(j);
  for (size_t k = 0; k < s->n_metrics; k++) {
    sd_json_key(j, s->metrics[k].name);
    sd_json_begin_object(j);
    sd_json_key(j, "value");
    sd_json_double(j, s->metrics[k].value);
    sd_json_key(j, "unit");
    sd_json_string(j, s->metrics[k].unit);
    sd_json_end_object(j);
  }
  sd_json_end_object(j);
  sd_json_key(j, "removed_particles");
  sd_json_begin_object(j);
  for (size_t k = 0; k < s->n_removals; k++) {
    sd_json_key(j, s->removals[k].reason);
    sd_json_int(j, s->removals[k].count);
  }
  sd_json_end_object(j);
  sd_json_end_object(j);
  int rc = sd_json_write_file(j, path, diag);
  sd_json_free(j);
  return rc;
}
