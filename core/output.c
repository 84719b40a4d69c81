/* HDF5 output file with frames, series, metrics, metadata, and the XDMF sidecar. */
#include "output.h"

#include "atomic_file.h"
#include "h5util.h"
#include "twin_file_driver.h"
#include <slsdem/errors.h>

#include <errno.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Rows of a series buffered before they are written (also written at each frame and at close). */
#define SERIES_BUFFER_ROWS 4096
/* Chunk length of the extendible series datasets. */
#define SERIES_CHUNK 1024
/* Stands for the HDF5 file name inside the stored XDMF grids: the name changes
 * from the partial file to the final one at close. */
#define XDMF_FILE_MARK '\x01'

typedef struct series {
  char *name, *unit;
  hid_t time, value; /* open datasets */
  hsize_t written;
  double *bt, *bv;
  size_t nb;
} series;

struct sd_output {
  char *path, *partial, *xdmf_path;
  hid_t file, frames, series_group, metrics;
  int64_t n_frames;
  series *ser;
  size_t n_ser;
  char *grids; /* XDMF text of every frame, with XDMF_FILE_MARK for the file name */
  size_t grids_len, grids_cap;
  int xdmf;
  int pending_rc; /* first error of series/metric calls, reported at the next diag */
  char pending[640];
};

static const char *base_name(const char *p) {
  const char *s = strrchr(p, '/');
  return s ? s + 1 : p;
}

static void pend(sd_output *o, int rc, const char *fmt, const char *name) {
  if (o->pending_rc)
    return;
  char detail[300]; /* HDF5's own reason, if any */
  sd_h5_last_error(detail, sizeof detail);
  char msg[300];
  snprintf(msg, sizeof msg, fmt, name ? name : "(null)");
  snprintf(o->pending, sizeof o->pending, "%s%s%s%s", msg, detail[0] ? " (" : "", detail,
           detail[0] ? ")" : "");
  o->pending_rc = rc;
}

static int report_pending(sd_output *o, sd_diag *diag) {
  int rc = o->pending_rc;
  if (rc)
    sd_diag_error(diag, (sd_mark){o->partial, 0, 0}, NULL, NULL, "%s", o->pending);
  o->pending_rc = 0;
  o->pending[0] = '\0';
  return rc;
}

int sd_output_component_name(char *buf, size_t len, const char *field, int components, int c) {
  static const char suffix[3] = {'x', 'y', 'z'};
  int n = components == 1 ? snprintf(buf, len, "%s", field)
                          : snprintf(buf, len, "%s_%c", field, suffix[c % 3]);
  return n < 0 || (size_t)n >= len ? -1 : 0;
}

/* ---- XDMF ---------------------------------------------------------------- */

static int grow(char **buf, size_t *cap, size_t need) {
  if (need <= *cap)
    return 0;
  size_t c = *cap ? *cap : 4096;
  while (c < need)
    c *= 2;
  char *b = realloc(*buf, c);
  if (!b)
    return -1;
  *buf = b;
  *cap = c;
  return 0;
}

typedef struct text {
  char *s;
  size_t len, cap;
  int failed;
} text;

static void text_put(text *t, const char *s, size_t n) {
  if (t->failed || grow(&t->s, &t->cap, t->len + n + 1) != 0) {
    t->failed = 1;
    return;
  }
  memcpy(t->s + t->len, s, n);
  t->len += n;
  t->s[t->len] = '\0';
}

static void text_printf(text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void text_printf(text *t, const char *fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (n < 0 || (size_t)n >= sizeof buf) {
    t->failed = 1;
    return;
  }
  text_put(t, buf, (size_t)n);
}

/* XML-escapes s (attribute values and text). */
static void text_xml(text *t, const char *s) {
  for (; *s; s++) {
    switch (*s) {
    case '&':
      text_put(t, "&amp;", 5);
      break;
    case '<':
      text_put(t, "&lt;", 4);
      break;
    case '>':
      text_put(t, "&gt;", 4);
      break;
    case '"':
      text_put(t, "&quot;", 6);
      break;
    case '\'':
      text_put(t, "&apos;", 6);
      break;
    default:
      text_put(t, s, 1);
    }
  }
}

static const char *xdmf_number_type(slsdem_field_type t, int *precision) {
  switch (t) {
  case SLSDEM_FIELD_REAL:
    *precision = 8;
    return "Float";
  case SLSDEM_FIELD_INT32:
    *precision = 4;
    return "Int";
  case SLSDEM_FIELD_INT64:
    *precision = 8;
    return "Int";
  }
  *precision = 8;
  return "Float";
}

static void xdmf_data_item(text *t, const char *frame, const char *dataset, size_t n,
                           slsdem_field_type type, const char *indent) {
  int precision;
  const char *nt = xdmf_number_type(type, &precision);
  text_printf(t,
              "%s<DataItem Dimensions=\"%zu\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">",
              indent, n, nt, precision);
  char mark[2] = {XDMF_FILE_MARK, 0};
  text_put(t, mark, 1);
  text_printf(t, ":/frames/%s/", frame);
  text_xml(t, dataset);
  text_put(t, "</DataItem>\n", 12);
}

/* Appends the grid of one frame to o->grids. */
static int xdmf_add_frame(sd_output *o, const char *frame, double time, size_t n,
                          const sd_field *const *fields, size_t nf) {
  text t = {o->grids, o->grids_len, o->grids_cap, 0};
  text_printf(&t, "      <Grid Name=\"frame_%s\" GridType=\"Uniform\">\n", frame);
  text_printf(&t, "        <Time Value=\"%.17g\"/>\n", time);
  text_printf(&t,
              "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%zu\" "
              "NodesPerElement=\"1\"/>\n",
              n);
  text_printf(&t, "        <Geometry GeometryType=\"X_Y_Z\">\n");
  const char *axes[3] = {"position_x", "position_y", "position_z"};
  for (int c = 0; c < 3; c++)
    xdmf_data_item(&t, frame, axes[c], n, SLSDEM_FIELD_REAL, "          ");
  text_printf(&t, "        </Geometry>\n");
  for (size_t k = 0; k < nf; k++) {
    const sd_field *f = fields[k];
    for (int c = 0; c < f->components; c++) {
      char ds[300];
      sd_output_component_name(ds, sizeof ds, f->name, f->components, c);
      text_put(&t, "        <Attribute Name=\"", 25);
      text_xml(&t, ds);
      text_printf(&t, "\" AttributeType=\"Scalar\" Center=\"Node\">\n");
      xdmf_data_item(&t, frame, ds, n, f->type, "          ");
      text_printf(&t, "        </Attribute>\n");
    }
  }
  text_printf(&t, "      </Grid>\n");
  o->grids = t.s;
  o->grids_len = t.len;
  o->grids_cap = t.cap;
  return t.failed ? -1 : 0;
}

/* Writes the whole sidecar atomically, naming h5_file (a path whose base name is used). */
static int xdmf_write(sd_output *o, const char *h5_file, sd_diag *diag) {
  if (!o->xdmf)
    return 0;
  text t = {0};
  text_printf(&t, "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n");
  text_printf(&t, "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n");
  text_printf(&t, "  <Domain>\n");
  text_printf(&t, "    <Grid Name=\"particles\" GridType=\"Collection\" "
                  "CollectionType=\"Temporal\">\n");
  const char *name = base_name(h5_file);
  for (size_t i = 0, start = 0; i <= o->grids_len; i++) {
    if (i == o->grids_len || o->grids[i] == XDMF_FILE_MARK) {
      text_put(&t, o->grids ? o->grids + start : "", i - start);
      if (i < o->grids_len)
        text_xml(&t, name);
      start = i + 1;
    }
  }
  text_printf(&t, "    </Grid>\n  </Domain>\n</Xdmf>\n");
  int rc = 0;
  if (t.failed) {
    sd_diag_error(diag, (sd_mark){o->xdmf_path, 0, 0}, NULL, NULL,
                  "out of memory while writing the XDMF sidecar");
    rc = SLSDEM_ERR_NOMEM;
  } else {
    char why[600];
    /* During the run the HDF5 file is not fsynced at its flushes, so neither
     * is the sidecar that names it (an fsync per frame cost up to 13 ms on a
     * busy disk); the last rewrite, naming the completed file, is durable. */
    int final = strcmp(h5_file, o->path) == 0;
    rc = final ? sd_atomic_write(o->xdmf_path, t.s, t.len, why, sizeof why)
               : sd_atomic_replace(o->xdmf_path, t.s, t.len, why, sizeof why);
    if (rc)
      sd_diag_error(diag, (sd_mark){o->xdmf_path, 0, 0}, why, NULL,
                    "cannot write the XDMF sidecar");
  }
  free(t.s);
  return rc;
}

/* ---- open ---------------------------------------------------------------- */

static int write_table(hid_t loc, const char *name, size_t rows, size_t cols,
                       const char *const *member_names, const char *const *const *columns) {
  int rc = -1;
  hid_t str = sd_h5_string_type(), ct = H5I_INVALID_HID, space = H5I_INVALID_HID,
        ds = H5I_INVALID_HID;
  const char **buf = NULL;
  if (str < 0)
    goto done;
  ct = H5Tcreate(H5T_COMPOUND, cols * sizeof(char *));
  if (ct < 0)
    goto done;
  for (size_t c = 0; c < cols; c++)
    if (H5Tinsert(ct, member_names[c], c * sizeof(char *), str) < 0)
      goto done;
  hsize_t dim = rows;
  space = H5Screate_simple(1, &dim, NULL);
  if (space < 0)
    goto done;
  ds = H5Dcreate2(loc, name, ct, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds < 0)
    goto done;
  if (rows > 0) {
    buf = malloc(rows * cols * sizeof *buf);
    if (!buf)
      goto done;
    for (size_t r = 0; r < rows; r++)
      for (size_t c = 0; c < cols; c++) {
        const char *v = columns[c] ? columns[c][r] : NULL;
        buf[r * cols + c] = v ? v : "";
      }
    if (H5Dwrite(ds, ct, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)
      goto done;
  }
  rc = sd_h5_close_written(&ds);
done:
  free(buf);
  sd_h5_close(&ds);
  sd_h5_close(&space);
  sd_h5_close(&ct);
  sd_h5_close(&str);
  return rc;
}

static int write_meta(sd_output *o, const sd_output_meta *m, sd_diag *diag) {
  sd_output_meta empty = {0};
  if (!m)
    m = &empty;
  hid_t meta = H5Gcreate2(o->file, "meta", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (meta < 0) {
    sd_h5_error(diag, o->partial, NULL, "cannot create group /meta");
    return SLSDEM_ERR_IO;
  }
  const char *pk[3] = {"key", "value", "unit"};
  const char *const *pc[3] = {m->param_keys, m->param_values, m->param_units};
  const char *mk[2] = {"name", "version"};
  const char *const *mc[2] = {m->module_names, m->module_versions};
  int bad = sd_h5_attr_string(o->file, "format", "slsdem-output") ||
            sd_h5_attr_int64(o->file, "format_version", 1) ||
            sd_h5_attr_string(meta, "pipeline_path", m->pipeline_path) ||
            sd_h5_attr_string(meta, "slsdem_version", m->slsdem_version) ||
            sd_h5_attr_int64(meta, "abi_major", m->abi_major) ||
            sd_h5_attr_int64(meta, "abi_minor", m->abi_minor) ||
            sd_h5_attr_uint64(meta, "seed", m->seed) || sd_h5_attr_int64(meta, "completed", 0) ||
            sd_h5_string_dataset(meta, "pipeline", m->pipeline_text) ||
            write_table(meta, "parameters", m->n_params, 3, pk, pc) ||
            write_table(meta, "modules", m->n_modules, 2, mk, mc);
  H5Gclose(meta);
  if (bad) {
    sd_h5_error(diag, o->partial, NULL, "cannot write the run's metadata under /meta");
    return SLSDEM_ERR_IO;
  }
  return 0;
}

/* The sidecar ends in ".xdmf2": ParaView then opens it directly with its
 * XDMF 2 reader, which draws X_Y_Z geometries. Its Xdmf3 readers (the ones
 * it picks for ".xdmf") read no points from an X_Y_Z geometry (ParaView 5.11). */
static char *xdmf_name_for(const char *path) {
  size_t n = strlen(path);
  if (n > 3 && strcmp(path + n - 3, ".h5") == 0) {
    char *s = malloc(n + 4);
    if (s) {
      memcpy(s, path, n - 3);
      strcpy(s + n - 3, ".xdmf2");
    }
    return s;
  }
  return sd_path_concat(path, ".xdmf2");
}

static void output_free(sd_output *o) {
  for (size_t k = 0; k < o->n_ser; k++) {
    sd_h5_close(&o->ser[k].time);
    sd_h5_close(&o->ser[k].value);
    free(o->ser[k].name);
    free(o->ser[k].unit);
    free(o->ser[k].bt);
    free(o->ser[k].bv);
  }
  free(o->ser);
  sd_h5_close(&o->frames);
  sd_h5_close(&o->series_group);
  sd_h5_close(&o->metrics);
  sd_h5_close(&o->file);
  free(o->grids);
  free(o->path);
  free(o->partial);
  free(o->xdmf_path);
  free(o);
}

/* File access with metadata-cache evictions off: metadata then reaches the
 * file only at a flush (after each frame), never halfway through a frame, so
 * a writer killed mid-frame leaves the metadata of the last flush intact. The
 * cache holds the metadata of one frame at most (a few kB). */
static hid_t no_eviction_fapl(void) {
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0)
    return fapl;
  H5AC_cache_config_t cfg;
  cfg.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  if (H5Pget_mdc_config(fapl, &cfg) < 0) {
    H5Pclose(fapl);
    return H5I_INVALID_HID;
  }
  cfg.evictions_enabled = 0;
  cfg.incr_mode = H5C_incr__off;
  cfg.flash_incr_mode = H5C_flash_incr__off;
  cfg.decr_mode = H5C_decr__off;
  if (H5Pset_mdc_config(fapl, &cfg) < 0) {
    H5Pclose(fapl);
    sd_h5_clear();
    return H5I_INVALID_HID;
  }
  return fapl;
}

int sd_output_open(sd_output **out, const char *path, const sd_output_meta *meta, int xdmf,
                   sd_diag *diag) {
  *out = NULL;
  sd_h5_quiet();
  sd_output *o = calloc(1, sizeof *o);
  if (!o) {
    sd_diag_error(diag, (sd_mark){path, 0, 0}, NULL, NULL, "out of memory opening output");
    return SLSDEM_ERR_NOMEM;
  }
  o->file = o->frames = o->series_group = o->metrics = H5I_INVALID_HID;
  o->xdmf = xdmf != 0;
  o->path = strdup(path);
  o->partial = sd_path_concat(path, ".partial");
  o->xdmf_path = o->xdmf ? xdmf_name_for(path) : NULL;
  if (!o->path || !o->partial || (o->xdmf && !o->xdmf_path)) {
    output_free(o);
    sd_diag_error(diag, (sd_mark){path, 0, 0}, NULL, NULL, "out of memory opening output");
    return SLSDEM_ERR_NOMEM;
  }
  /* A complete file at path must mean "this run completed". */
  if (unlink(path) != 0 && errno != ENOENT) {
    sd_diag_error(diag, (sd_mark){path, 0, 0}, strerror(errno),
                  "check the permissions of the output directory",
                  "cannot remove the previous output file");
    output_free(o);
    return SLSDEM_ERR_IO;
  }
  hid_t fapl = no_eviction_fapl();
  if (fapl < 0)
    fapl = H5Pcreate(H5P_FILE_ACCESS);
  /* The twin file driver commits each flush atomically, by exchanging two
   * names or by a hard link; where the file system allows neither, the file
   * is written in place and a kill during a flush can leave it unreadable. */
  char why[600];
  sd_twin_mode mode = sd_twin_choose_mode(o->partial, why, sizeof why);
  if (mode == SD_TWIN_IN_PLACE)
    fprintf(stderr,
            "slsdem: output: warning: %s: %s; the file is written in place, and a run killed "
            "while it flushes a frame can leave it unreadable\n",
            o->partial, why);
  if (fapl < 0 || sd_twin_set_driver(fapl, mode) < 0) {
    sd_h5_error(diag, o->partial, NULL, "cannot set up the driver of the output file");
    sd_h5_close(&fapl);
    output_free(o);
    return SLSDEM_ERR_IO;
  }
  o->file = H5Fcreate(o->partial, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  if (o->file < 0) {
    /* Report before any other HDF5 call: each one clears the error stack. */
    sd_h5_error(diag, o->partial, "check that the output directory exists and is writable",
                "cannot create the output file");
    sd_h5_close(&fapl);
    output_free(o);
    return SLSDEM_ERR_IO;
  }
  sd_h5_close(&fapl);
  int rc = write_meta(o, meta, diag);
  if (!rc) {
    o->frames = H5Gcreate2(o->file, "frames", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    o->series_group = H5Gcreate2(o->file, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    o->metrics = H5Gcreate2(o->file, "metrics", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (o->frames < 0 || o->series_group < 0 || o->metrics < 0 ||
        sd_h5_attr_int64(o->frames, "count", 0) < 0) {
      sd_h5_error(diag, o->partial, NULL, "cannot create the groups /frames, /series, /metrics");
      rc = SLSDEM_ERR_IO;
    }
  }
  if (!rc && H5Fflush(o->file, H5F_SCOPE_GLOBAL) < 0) {
    sd_h5_error(diag, o->partial, NULL, "cannot flush the output file");
    rc = SLSDEM_ERR_IO;
  }
  if (!rc)
    rc = xdmf_write(o, o->partial, diag);
  if (rc) {
    sd_output_abort(o);
    return rc;
  }
  *out = o;
  return 0;
}

/* ---- series and metrics -------------------------------------------------- */

static int series_flush(sd_output *o, series *s) {
  if (s->nb == 0)
    return 0;
  hsize_t start = s->written, count = s->nb, total = s->written + s->nb;
  hid_t ds[2] = {s->time, s->value};
  const double *buf[2] = {s->bt, s->bv};
  for (int k = 0; k < 2; k++) {
    hid_t fs = H5I_INVALID_HID, ms = H5I_INVALID_HID;
    int bad = H5Dset_extent(ds[k], &total) < 0 || (fs = H5Dget_space(ds[k])) < 0 ||
              H5Sselect_hyperslab(fs, H5S_SELECT_SET, &start, NULL, &count, NULL) < 0 ||
              (ms = H5Screate_simple(1, &count, NULL)) < 0 ||
              H5Dwrite(ds[k], H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, buf[k]) < 0;
    sd_h5_close(&fs);
    sd_h5_close(&ms);
    if (bad) {
      pend(o, SLSDEM_ERR_IO, "cannot write series '%s'", s->name);
      return SLSDEM_ERR_IO;
    }
  }
  s->written = total;
  s->nb = 0;
  return 0;
}

static int series_flush_all(sd_output *o) {
  int rc = 0;
  for (size_t k = 0; k < o->n_ser; k++)
    if (series_flush(o, &o->ser[k]) && !rc)
      rc = SLSDEM_ERR_IO;
  return rc;
}

static hid_t series_dataset(hid_t group, const char *name, const char *unit) {
  hsize_t dim = 0, maxdim = H5S_UNLIMITED, chunk = SERIES_CHUNK;
  hid_t space = H5Screate_simple(1, &dim, &maxdim), dcpl = H5Pcreate(H5P_DATASET_CREATE),
        ds = H5I_INVALID_HID;
  if (space >= 0 && dcpl >= 0 && H5Pset_chunk(dcpl, 1, &chunk) >= 0)
    ds = H5Dcreate2(group, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  if (ds >= 0 && sd_h5_attr_string(ds, "unit", unit) < 0)
    sd_h5_close(&ds);
  sd_h5_close(&space);
  sd_h5_close(&dcpl);
  return ds;
}

static series *series_find_or_create(sd_output *o, const char *name, const char *unit) {
  for (size_t k = 0; k < o->n_ser; k++)
    if (strcmp(o->ser[k].name, name) == 0)
      return &o->ser[k];
  series *ss = realloc(o->ser, (o->n_ser + 1) * sizeof *ss);
  if (!ss)
    return NULL;
  o->ser = ss;
  series *s = &ss[o->n_ser];
  memset(s, 0, sizeof *s);
  s->time = s->value = H5I_INVALID_HID;
  s->name = strdup(name);
  s->unit = strdup(unit ? unit : "");
  s->bt = malloc(SERIES_BUFFER_ROWS * sizeof *s->bt);
  s->bv = malloc(SERIES_BUFFER_ROWS * sizeof *s->bv);
  if (!s->name || !s->unit || !s->bt || !s->bv) {
    free(s->name);
    free(s->unit);
    free(s->bt);
    free(s->bv);
    return NULL;
  }
  hid_t g = H5Gcreate2(o->series_group, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g >= 0 && sd_h5_attr_string(g, "unit", s->unit) == 0) {
    s->time = series_dataset(g, "time", "s");
    s->value = series_dataset(g, "value", s->unit);
  }
  sd_h5_close(&g);
  if (s->time < 0 || s->value < 0) {
    sd_h5_close(&s->time);
    sd_h5_close(&s->value);
    free(s->name);
    free(s->unit);
    free(s->bt);
    free(s->bv);
    return NULL;
  }
  o->n_ser++;
  return s;
}

int sd_output_series(sd_output *o, const char *name, const char *unit, double time, double value) {
  sd_h5_quiet(); /* and forget failures of earlier calls */
  if (!sd_h5_name_ok(name)) {
    pend(o, SLSDEM_ERR_INVALID, "invalid series name '%s' (empty, or contains '/')", name);
    return SLSDEM_ERR_INVALID;
  }
  series *s = series_find_or_create(o, name, unit);
  if (!s) {
    pend(o, SLSDEM_ERR_IO, "cannot create series '%s'", name);
    return SLSDEM_ERR_IO;
  }
  if (strcmp(s->unit, unit ? unit : "") != 0) {
    pend(o, SLSDEM_ERR_INVALID, "series '%s' written with two different units", name);
    return SLSDEM_ERR_INVALID;
  }
  s->bt[s->nb] = time;
  s->bv[s->nb] = value;
  s->nb++;
  if (s->nb == SERIES_BUFFER_ROWS)
    return series_flush(o, s);
  return 0;
}

int sd_output_metric(sd_output *o, const char *name, const char *unit, double value) {
  sd_h5_quiet(); /* and forget failures of earlier calls */
  if (!sd_h5_name_ok(name)) {
    pend(o, SLSDEM_ERR_INVALID, "invalid metric name '%s' (empty, or contains '/')", name);
    return SLSDEM_ERR_INVALID;
  }
  hid_t ds = H5I_INVALID_HID, space = H5I_INVALID_HID;
  int bad = 1;
  htri_t exists = H5Lexists(o->metrics, name, H5P_DEFAULT);
  if (exists > 0)
    ds = H5Dopen2(o->metrics, name, H5P_DEFAULT);
  else if (exists == 0 && (space = H5Screate(H5S_SCALAR)) >= 0)
    ds = H5Dcreate2(o->metrics, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds >= 0)
    bad = H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value) < 0 ||
          sd_h5_attr_string(ds, "unit", unit) < 0;
  if (sd_h5_close_written(&ds) < 0)
    bad = 1;
  sd_h5_close(&space);
  if (bad) {
    pend(o, SLSDEM_ERR_IO, "cannot write metric '%s'", name);
    return SLSDEM_ERR_IO;
  }
  return 0;
}

/* ---- frames -------------------------------------------------------------- */

/* Resolves the fields of a frame: id, position, radius, then the named ones. */
static int frame_fields(sd_output *o, const sd_field_set *p, const char *const *names, size_t n,
                        const sd_field ***out, size_t *nout, sd_diag *diag) {
  const sd_field **fs = malloc((p->n_fields + 3) * sizeof *fs);
  if (!fs) {
    sd_diag_error(diag, (sd_mark){o->partial, 0, 0}, NULL, NULL, "out of memory");
    return SLSDEM_ERR_NOMEM;
  }
  size_t nf = 0;
  int rc = 0;
  const char *always[3] = {"id", "position", "radius"};
  for (size_t k = 0; k < n + 3 && !rc; k++) {
    const char *name = k < 3 ? always[k] : names[k - 3];
    const sd_field *f = name ? sd_field_set_find(p, name) : NULL;
    if (!f) {
      const char **cand = malloc((p->n_fields + 1) * sizeof *cand);
      for (size_t i = 0; cand && i < p->n_fields; i++)
        cand[i] = p->fields[i].name;
      const char *dym = cand && name ? sd_did_you_mean(name, cand, p->n_fields) : NULL;
      char hint[300];
      if (dym)
        snprintf(hint, sizeof hint, "did you mean '%s'?", dym);
      else
        snprintf(hint, sizeof hint,
                 "only fields that the core or a loaded module declares can be "
                 "written");
      sd_diag_error(diag, (sd_mark){o->partial, 0, 0}, NULL, hint,
                    "cannot write field '%s' to an output frame: no such particle field",
                    name ? name : "(null)");
      free(cand);
      rc = SLSDEM_ERR_INVALID;
    } else if (!(f->flags & SLSDEM_FIELD_OUTPUT)) {
      sd_diag_error(diag, (sd_mark){o->partial, 0, 0}, NULL,
                    "its creator does not mark it SLSDEM_FIELD_OUTPUT",
                    "field '%s' (created by %s) may not be written to output frames", f->name,
                    f->creator);
      rc = SLSDEM_ERR_INVALID;
    } else if (!sd_h5_name_ok(f->name)) {
      sd_diag_error(diag, (sd_mark){o->partial, 0, 0}, NULL, NULL,
                    "field name '%s' cannot be an HDF5 dataset name", f->name);
      rc = SLSDEM_ERR_INVALID;
    } else {
      int dup = 0;
      for (size_t i = 0; i < nf; i++)
        dup |= fs[i] == f;
      if (!dup)
        fs[nf++] = f;
    }
  }
  if (rc) {
    free(fs);
    return rc;
  }
  *out = fs;
  *nout = nf;
  return 0;
}

static int write_component(hid_t group, const char *name, const sd_field *f, int c, size_t n) {
  int rc = -1;
  hsize_t dim = n;
  hid_t space = H5Screate_simple(1, &dim, NULL), dcpl = H5Pcreate(H5P_DATASET_CREATE),
        ds = H5I_INVALID_HID;
  if (space < 0 || dcpl < 0 || H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER) < 0)
    goto done;
  ds = H5Dcreate2(group, name, sd_h5_file_type(f->type), space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  if (ds < 0)
    goto done;
  if (n > 0 && H5Dwrite(ds, sd_h5_mem_type(f->type), H5S_ALL, H5S_ALL, H5P_DEFAULT, f->data[c]) < 0)
    goto done;
  if (sd_h5_attr_string(ds, "unit", f->unit) < 0)
    goto done;
  rc = sd_h5_close_written(&ds);
done:
  sd_h5_close(&ds);
  sd_h5_close(&dcpl);
  sd_h5_close(&space);
  return rc;
}

int sd_output_frame(sd_output *o, double time, int64_t step, const sd_field_set *particles,
                    const char *const *field_names, size_t n_field_names, sd_diag *diag) {
  sd_h5_quiet(); /* and forget failures of earlier calls */
  int rc = report_pending(o, diag);
  if (rc)
    return rc;
  const sd_field **fs;
  size_t nf;
  rc = frame_fields(o, particles, field_names, n_field_names, &fs, &nf, diag);
  if (rc)
    return rc;
  char frame[32];
  snprintf(frame, sizeof frame, "%06" PRId64, o->n_frames);
  size_t n = particles->n;
  hid_t g = H5Gcreate2(o->frames, frame, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) {
    sd_h5_error(diag, o->partial, NULL, "cannot create group /frames/%s", frame);
    free(fs);
    return SLSDEM_ERR_IO;
  }
  int bad = sd_h5_attr_double(g, "time", time) || sd_h5_attr_int64(g, "step", step) ||
            sd_h5_attr_uint64(g, "n_particles", (uint64_t)n);
  char ds[300] = "attributes";
  for (size_t k = 0; k < nf && !bad; k++)
    for (int c = 0; c < fs[k]->components && !bad; c++) {
      sd_output_component_name(ds, sizeof ds, fs[k]->name, fs[k]->components, c);
      bad = write_component(g, ds, fs[k], c, n);
    }
  H5Gclose(g);
  if (bad) {
    sd_h5_error(diag, o->partial, NULL, "cannot write /frames/%s/%s", frame, ds);
    H5Ldelete(o->frames, frame, H5P_DEFAULT); /* leave no half frame */
    sd_h5_clear();
    free(fs);
    return SLSDEM_ERR_IO;
  }
  o->n_frames++;
  if (sd_h5_attr_int64(o->frames, "count", o->n_frames) < 0) {
    sd_h5_error(diag, o->partial, NULL, "cannot update /frames count");
    free(fs);
    return SLSDEM_ERR_IO;
  }
  series_flush_all(o);
  rc = report_pending(o, diag);
  if (!rc && H5Fflush(o->file, H5F_SCOPE_GLOBAL) < 0) {
    sd_h5_error(diag, o->partial, NULL, "cannot flush the output file after frame %s", frame);
    rc = SLSDEM_ERR_IO;
  }
  /* An empty frame cannot be drawn; it stays in the HDF5 file but not in the XDMF. */
  if (!rc && o->xdmf && n > 0) {
    if (xdmf_add_frame(o, frame, time, n, fs, nf) != 0) {
      sd_diag_error(diag, (sd_mark){o->xdmf_path, 0, 0}, NULL, NULL,
                    "out of memory while writing the XDMF sidecar");
      rc = SLSDEM_ERR_NOMEM;
    } else
      rc = xdmf_write(o, o->partial, diag);
  }
  free(fs);
  return rc;
}

/* ---- close and abort ----------------------------------------------------- */

int sd_output_close(sd_output *o, int completed, sd_diag *diag) {
  if (!o)
    return 0;
  sd_h5_quiet();
  series_flush_all(o);
  int rc = report_pending(o, diag);
  if (!rc && completed) {
    hid_t meta = H5Gopen2(o->file, "meta", H5P_DEFAULT);
    if (meta < 0 || sd_h5_attr_int64(meta, "completed", 1) < 0) {
      sd_h5_error(diag, o->partial, NULL, "cannot mark the output file completed");
      rc = SLSDEM_ERR_IO;
    }
    sd_h5_close(&meta);
  }
  for (size_t k = 0; k < o->n_ser; k++) {
    sd_h5_close(&o->ser[k].time);
    sd_h5_close(&o->ser[k].value);
  }
  sd_h5_close(&o->frames);
  sd_h5_close(&o->series_group);
  sd_h5_close(&o->metrics);
  /* flushed first, so that a failure is reported here and the close has
   * nothing left to write (a failed close leaves HDF5 1.10 half torn down) */
  if (!rc && H5Fflush(o->file, H5F_SCOPE_GLOBAL) < 0) {
    sd_h5_error(diag, o->partial, NULL, "cannot flush the output file");
    rc = SLSDEM_ERR_IO;
  }
  const int closed = sd_h5_close_twin(&o->file, diag, !rc, o->partial, "the output file");
  rc = rc ? rc : closed;
  char why[1200];
  if (!rc && completed) {
    rc = sd_atomic_commit(o->partial, o->path, why, sizeof why);
    if (rc)
      sd_diag_error(diag, (sd_mark){o->path, 0, 0}, why, NULL,
                    "cannot move the finished output file into place");
    else
      rc = xdmf_write(o, o->path, diag);
  } else if (!rc) {
    rc = sd_fsync_path(o->partial, why, sizeof why);
    if (rc)
      sd_diag_error(diag, (sd_mark){o->partial, 0, 0}, why, NULL, "cannot sync the output file");
  }
  output_free(o);
  return rc;
}

void sd_output_abort(sd_output *o) {
  if (!o)
    return;
  sd_h5_close(&o->frames);
  sd_h5_close(&o->series_group);
  sd_h5_close(&o->metrics);
  for (size_t k = 0; k < o->n_ser; k++) {
    sd_h5_close(&o->ser[k].time);
    sd_h5_close(&o->ser[k].value);
  }
  (void)sd_h5_close_twin(&o->file, NULL, 0, o->partial, "the output file"); /* removed below */
  sd_h5_clear();
  unlink(o->partial);
  if (o->xdmf_path) {
    unlink(o->xdmf_path);
    char *tmp = sd_path_concat(o->xdmf_path, ".tmp");
    if (tmp)
      unlink(tmp);
    free(tmp);
  }
  output_free(o);
}

const char *sd_output_partial_path(const sd_output *o) { return o->partial; }
const char *sd_output_xdmf_path(const sd_output *o) { return o->xdmf_path; }

long sd_output_open_object_count(const sd_output *o) {
  return o->file < 0 ? 0 : (long)H5Fget_obj_count(o->file, H5F_OBJ_ALL);
}
