/* Checkpoint files: write (temp + fsync + rename) and verified restore. */
#include "checkpoint.h"

#include "atomic_file.h"
#include "h5util.h"
#include "twin_file_driver.h"
#include <slsdem/errors.h>

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define CHECKPOINT_FORMAT "slsdem-checkpoint"
#define CHECKPOINT_FORMAT_VERSION 1

static sd_checkpoint_hook test_hook;
static void *test_hook_user;

void sd_checkpoint_set_test_hook(sd_checkpoint_hook hook, void *user) {
  test_hook = hook;
  test_hook_user = user;
}

static void stage(const char *name) {
  if (test_hook)
    test_hook(name, test_hook_user);
}

static const char *type_name(slsdem_field_type t) {
  switch (t) {
  case SLSDEM_FIELD_REAL:
    return "real";
  case SLSDEM_FIELD_INT32:
    return "int32";
  case SLSDEM_FIELD_INT64:
    return "int64";
  }
  return "unknown";
}

/* ---- write --------------------------------------------------------------- */

/* One field as a (components, n) dataset: row c holds component c. */
static int write_field(hid_t group, const sd_field *f, size_t n) {
  int rc = -1;
  hsize_t dims[2] = {(hsize_t)f->components, n};
  hid_t fs = H5Screate_simple(2, dims, NULL), ms = H5I_INVALID_HID, ds = H5I_INVALID_HID,
        dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (fs < 0 || dcpl < 0 || H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER) < 0)
    goto done;
  ds = H5Dcreate2(group, f->name, sd_h5_file_type(f->type), fs, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  if (ds < 0)
    goto done;
  if (n > 0) {
    hsize_t count = n;
    ms = H5Screate_simple(1, &count, NULL);
    if (ms < 0)
      goto done;
    for (int c = 0; c < f->components; c++) {
      hsize_t start[2] = {(hsize_t)c, 0}, cnt[2] = {1, n};
      if (H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, cnt, NULL) < 0 ||
          H5Dwrite(ds, sd_h5_mem_type(f->type), ms, fs, H5P_DEFAULT, f->data[c]) < 0)
        goto done;
    }
  }
  if (sd_h5_attr_string(ds, "unit", f->unit) < 0 ||
      sd_h5_attr_string(ds, "creator", f->creator) < 0)
    goto done;
  rc = sd_h5_close_written(&ds);
done:
  sd_h5_close(&ds);
  sd_h5_close(&ms);
  sd_h5_close(&fs);
  sd_h5_close(&dcpl);
  return rc;
}

/* Writes every CHECKPOINT field of set into a new group; *failed names what failed. */
static int write_set(hid_t loc, const char *group, const sd_field_set *set, char *failed,
                     size_t failed_len) {
  hid_t g = H5Gcreate2(loc, group, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) {
    snprintf(failed, failed_len, "group /%s", group);
    return -1;
  }
  int rc = sd_h5_attr_uint64(g, "n", (uint64_t)set->n);
  if (rc)
    snprintf(failed, failed_len, "attribute n of %s", group);
  for (size_t k = 0; k < set->n_fields && !rc; k++) {
    const sd_field *f = &set->fields[k];
    if (!(f->flags & SLSDEM_FIELD_CHECKPOINT))
      continue;
    if (!sd_h5_name_ok(f->name) || write_field(g, f, set->n) < 0) {
      snprintf(failed, failed_len, "field '%s' of %s", f->name, group);
      rc = -1;
    }
  }
  H5Gclose(g);
  return rc;
}

static int write_int64_dataset(hid_t loc, const char *name, const int64_t *v, size_t n) {
  hsize_t dim = n;
  hid_t space = H5Screate_simple(1, &dim, NULL), ds = H5I_INVALID_HID;
  int rc = -1;
  if (space >= 0)
    ds = H5Dcreate2(loc, name, H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds >= 0 && (n == 0 || H5Dwrite(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0))
    rc = sd_h5_close_written(&ds);
  sd_h5_close(&ds);
  sd_h5_close(&space);
  return rc;
}

static int write_pairs(hid_t file, const sd_pairs *pairs, char *failed, size_t failed_len) {
  static const sd_field_set no_fields;
  const sd_field_set *set = pairs ? &pairs->set : &no_fields;
  size_t n = set->n;
  hid_t g = H5Gcreate2(file, "pairs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  int rc = g < 0 || sd_h5_attr_uint64(g, "n", (uint64_t)n) < 0 ||
           write_int64_dataset(g, "gid_lo", pairs ? pairs->gid_lo : NULL, n) < 0 ||
           write_int64_dataset(g, "gid_hi", pairs ? pairs->gid_hi : NULL, n) < 0;
  if (rc)
    snprintf(failed, failed_len, "the pair keys under /pairs");
  else
    rc = write_set(g, "fields", set, failed, failed_len);
  sd_h5_close(&g);
  return rc;
}

static int write_blobs(hid_t file, const sd_blob *blobs, size_t n, char *failed,
                       size_t failed_len) {
  hid_t g = H5Gcreate2(file, "blobs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0 || sd_h5_attr_uint64(g, "n", (uint64_t)n) < 0) {
    snprintf(failed, failed_len, "group /blobs");
    sd_h5_close(&g);
    return -1;
  }
  int rc = 0;
  for (size_t k = 0; k < n && !rc; k++) {
    char name[32];
    snprintf(name, sizeof name, "%06zu", k);
    hsize_t dim = blobs[k].bytes;
    hid_t space = H5Screate_simple(1, &dim, NULL), ds = H5I_INVALID_HID;
    rc = -1;
    if (space >= 0)
      ds = H5Dcreate2(g, name, H5T_STD_U8LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (ds >= 0 &&
        (dim == 0 ||
         H5Dwrite(ds, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, blobs[k].data) >= 0) &&
        sd_h5_attr_string(ds, "owner", blobs[k].owner) == 0 &&
        sd_h5_attr_string(ds, "key", blobs[k].key) == 0)
      rc = sd_h5_close_written(&ds);
    if (rc)
      snprintf(failed, failed_len, "blob %zu (%s/%s)", k, blobs[k].owner, blobs[k].key);
    sd_h5_close(&ds);
    sd_h5_close(&space);
  }
  H5Gclose(g);
  return rc;
}

int sd_checkpoint_write(const char *path, double time, int64_t step, int64_t next_id,
                        const sd_field_set *particles, const sd_pairs *pairs, const sd_blob *blobs,
                        size_t n_blobs, sd_diag *diag) {
  sd_h5_quiet();
  sd_mark at = {path, 0, 0};
  for (size_t k = 0; k < n_blobs; k++)
    if (!blobs[k].owner || !blobs[k].key || (blobs[k].bytes > 0 && !blobs[k].data)) {
      sd_diag_error(diag, at, NULL, NULL, "checkpoint blob %zu has no owner, key or data", k);
      return SLSDEM_ERR_INVALID;
    }
  if (pairs && pairs->set.n > 0 && (!pairs->gid_lo || !pairs->gid_hi)) {
    sd_diag_error(diag, at, NULL, NULL, "checkpoint: pairs without gid keys");
    return SLSDEM_ERR_INVALID;
  }
  char *tmp = sd_path_concat(path, ".tmp");
  if (!tmp) {
    sd_diag_error(diag, at, NULL, NULL, "out of memory writing a checkpoint");
    return SLSDEM_ERR_NOMEM;
  }
  /* The temporary file is written in place and renamed only when complete;
   * the twin file driver's in-place mode does what HDF5's default driver
   * does, and lets the tests fail its writes (sd_twin_fault_arm). */
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  hid_t file = fapl >= 0 && sd_twin_set_driver(fapl, SD_TWIN_IN_PLACE) == 0
                   ? H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl)
                   : H5I_INVALID_HID;
  if (file < 0) {
    /* report before any other HDF5 call: each one clears the error stack */
    sd_h5_error(diag, tmp, "check that the checkpoint directory exists and is writable",
                "cannot create the checkpoint file");
    sd_h5_close(&fapl);
    free(tmp);
    return SLSDEM_ERR_IO;
  }
  sd_h5_close(&fapl);
  stage("created");
  char failed[400] = "the header attributes";
  int bad = sd_h5_attr_string(file, "format", CHECKPOINT_FORMAT) ||
            sd_h5_attr_int64(file, "format_version", CHECKPOINT_FORMAT_VERSION) ||
            sd_h5_attr_string(file, "slsdem_version", SLSDEM_VERSION) ||
            sd_h5_attr_double(file, "time", time) || sd_h5_attr_int64(file, "step", step) ||
            sd_h5_attr_int64(file, "next_id", next_id);
  if (!bad) {
    bad = write_set(file, "particles", particles, failed, sizeof failed);
    stage("particles");
  }
  if (!bad) {
    bad = write_pairs(file, pairs, failed, sizeof failed);
    stage("pairs");
  }
  if (!bad) {
    bad = write_blobs(file, blobs, n_blobs, failed, sizeof failed);
    stage("blobs");
  }
  /* Flushed before the close, so that a failure to write is reported here
   * and the close has nothing left to write: HDF5 1.10 keeps a file whose
   * close failed half torn down, and a second close crashes it. */
  if (!bad && H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) {
    snprintf(failed, sizeof failed, "the file's metadata (at its flush)");
    bad = 1;
  }
  if (!bad)
    stage("flushed");
  if (bad)
    sd_h5_error(diag, tmp, NULL, "cannot write %s to the checkpoint", failed);
  if (sd_h5_close_twin(&file, diag, !bad, tmp, "the checkpoint file"))
    bad = 1;
  int rc = 0;
  if (bad) {
    unlink(tmp);
    rc = SLSDEM_ERR_IO;
  } else {
    stage("closed");
    char why[600];
    rc = sd_atomic_commit(tmp, path, why, sizeof why);
    if (rc) {
      sd_diag_error(diag, at, why, NULL, "cannot move the new checkpoint into place");
      unlink(tmp);
    } else
      stage("renamed");
  }
  free(tmp);
  return rc;
}

/* ---- read ---------------------------------------------------------------- */

/* Field type of a stored dataset, or 0 when it is none of ours. */
static slsdem_field_type stored_type(hid_t ds) {
  hid_t t = H5Dget_type(ds);
  if (t < 0)
    return 0;
  slsdem_field_type r = 0;
  H5T_class_t cls = H5Tget_class(t);
  size_t size = H5Tget_size(t);
  if (cls == H5T_FLOAT && size == 8)
    r = SLSDEM_FIELD_REAL;
  else if (cls == H5T_INTEGER && H5Tget_sign(t) == H5T_SGN_2 && size == 4)
    r = SLSDEM_FIELD_INT32;
  else if (cls == H5T_INTEGER && H5Tget_sign(t) == H5T_SGN_2 && size == 8)
    r = SLSDEM_FIELD_INT64;
  H5Tclose(t);
  return r;
}

typedef struct names {
  char **v;
  size_t n;
} names;

/* Names of the links of a group (by index: portable across HDF5 1.10 to 1.14). */
static int collect_names(hid_t g, names *nm) {
  H5G_info_t info;
  if (H5Gget_info(g, &info) < 0)
    return -1;
  nm->v = calloc(info.nlinks ? info.nlinks : 1, sizeof *nm->v);
  if (!nm->v)
    return -1;
  for (hsize_t k = 0; k < info.nlinks; k++) {
    ssize_t len = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, NULL, 0, H5P_DEFAULT);
    if (len < 0 || !(nm->v[k] = malloc((size_t)len + 1)))
      return -1;
    nm->n++;
    if (H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, nm->v[k], (size_t)len + 1,
                           H5P_DEFAULT) < 0)
      return -1;
  }
  return 0;
}

static void names_free(names *nm) {
  for (size_t k = 0; k < nm->n; k++)
    free(nm->v[k]);
  free(nm->v);
}

/* Checks that group g holds exactly the CHECKPOINT fields of set, with their
 * types and component counts and n rows. Reports every difference. */
static int check_set(hid_t g, const char *what, const sd_field_set *set, uint64_t n,
                     const char *file, sd_diag *diag) {
  sd_mark at = {file, 0, 0};
  int errors = 0;
  for (size_t k = 0; k < set->n_fields; k++) {
    const sd_field *f = &set->fields[k];
    if (!(f->flags & SLSDEM_FIELD_CHECKPOINT))
      continue;
    htri_t ex = sd_h5_name_ok(f->name) ? H5Lexists(g, f->name, H5P_DEFAULT) : 0;
    if (ex <= 0) {
      sd_h5_clear();
      sd_diag_error(diag, at, NULL,
                    "restart with the pipeline that wrote the checkpoint (same modules)",
                    "checkpoint lacks %s field '%s' (%s, %d component(s), declared by %s)", what,
                    f->name, type_name(f->type), f->components, f->creator);
      errors++;
      continue;
    }
    hid_t ds = H5Dopen2(g, f->name, H5P_DEFAULT);
    hid_t space = ds >= 0 ? H5Dget_space(ds) : H5I_INVALID_HID;
    hsize_t dims[2] = {0, 0};
    int rank = space >= 0 ? H5Sget_simple_extent_ndims(space) : -1;
    if (rank == 2)
      H5Sget_simple_extent_dims(space, dims, NULL);
    slsdem_field_type t = ds >= 0 ? stored_type(ds) : 0;
    sd_h5_close(&space);
    sd_h5_close(&ds);
    sd_h5_clear();
    if (rank != 2 || t == 0) {
      sd_diag_error(diag, at, NULL, NULL, "checkpoint %s field '%s' is not a field dataset", what,
                    f->name);
      errors++;
    } else if (t != f->type || dims[0] != (hsize_t)f->components) {
      sd_diag_error(diag, at, NULL,
                    "restart with the pipeline that wrote the checkpoint (same modules)",
                    "checkpoint %s field '%s' is %s with %d component(s), but this pipeline "
                    "declares it %s with %d component(s)",
                    what, f->name, type_name(t), (int)dims[0], type_name(f->type), f->components);
      errors++;
    } else if (dims[1] != n) {
      sd_diag_error(diag, at, NULL, NULL,
                    "checkpoint %s field '%s' has %" PRIu64 " rows, expected %" PRIu64, what,
                    f->name, (uint64_t)dims[1], n);
      errors++;
    }
  }
  names nm = {0};
  if (collect_names(g, &nm) < 0) {
    sd_h5_error(diag, file, NULL, "cannot list the %s fields of the checkpoint", what);
    errors++;
  }
  for (size_t k = 0; k < nm.n; k++) {
    const sd_field *f = sd_field_set_find(set, nm.v[k]);
    if (!f || !(f->flags & SLSDEM_FIELD_CHECKPOINT)) {
      sd_diag_error(diag, at, NULL,
                    "restart with the pipeline that wrote the checkpoint (same modules)",
                    "checkpoint holds %s field '%s', which this pipeline %s", what, nm.v[k],
                    f ? "does not checkpoint" : "does not declare");
      errors++;
    }
  }
  names_free(&nm);
  return errors ? SLSDEM_ERR_INVALID : 0;
}

static int read_field(hid_t g, sd_field *f, size_t n) {
  if (n == 0)
    return 0;
  int rc = -1;
  hid_t ds = H5Dopen2(g, f->name, H5P_DEFAULT), fs = H5I_INVALID_HID, ms = H5I_INVALID_HID;
  hsize_t count = n;
  if (ds < 0 || (fs = H5Dget_space(ds)) < 0 || (ms = H5Screate_simple(1, &count, NULL)) < 0)
    goto done;
  for (int c = 0; c < f->components; c++) {
    hsize_t start[2] = {(hsize_t)c, 0}, cnt[2] = {1, n};
    if (H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, cnt, NULL) < 0 ||
        H5Dread(ds, sd_h5_mem_type(f->type), ms, fs, H5P_DEFAULT, f->data[c]) < 0)
      goto done;
  }
  rc = 0;
done:
  sd_h5_close(&ms);
  sd_h5_close(&fs);
  sd_h5_close(&ds);
  return rc;
}

static int read_set(hid_t g, const char *what, sd_field_set *set, size_t n, const char *file,
                    sd_diag *diag) {
  /* Resizing from 0 gives every row of the fields that are not checkpointed
   * their initial value, so a restart never depends on what the stores held. */
  if (sd_field_set_resize(set, 0) != 0 || sd_field_set_resize(set, n) != 0) {
    sd_diag_error(diag, (sd_mark){file, 0, 0}, NULL, NULL, "out of memory restoring %zu %s rows", n,
                  what);
    return SLSDEM_ERR_NOMEM;
  }
  for (size_t k = 0; k < set->n_fields; k++) {
    sd_field *f = &set->fields[k];
    if ((f->flags & SLSDEM_FIELD_CHECKPOINT) && read_field(g, f, n) < 0) {
      sd_h5_error(diag, file, NULL, "cannot read %s field '%s' from the checkpoint", what, f->name);
      return SLSDEM_ERR_IO;
    }
  }
  return 0;
}

static int read_int64_dataset(hid_t g, const char *name, int64_t *v, size_t n) {
  hid_t ds = H5Dopen2(g, name, H5P_DEFAULT), space = H5I_INVALID_HID;
  int rc = -1;
  hsize_t dim = 0;
  if (ds >= 0 && (space = H5Dget_space(ds)) >= 0 && H5Sget_simple_extent_ndims(space) == 1 &&
      H5Sget_simple_extent_dims(space, &dim, NULL) == 1 && dim == n &&
      (n == 0 || H5Dread(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0))
    rc = 0;
  sd_h5_close(&space);
  sd_h5_close(&ds);
  return rc;
}

typedef struct id_row {
  int64_t id;
  size_t row;
} id_row;

static int cmp_id_row(const void *a, const void *b) {
  int64_t x = ((const id_row *)a)->id, y = ((const id_row *)b)->id;
  return (x > y) - (x < y);
}

static const id_row *find_id(const id_row *v, size_t n, int64_t id) {
  id_row key = {id, 0};
  return bsearch(&key, v, n, sizeof *v, cmp_id_row);
}

/* Rebuilds pairs->list from the keys, using the restored particle ids. */
static int rebuild_pair_rows(sd_pairs *pairs, const sd_field_set *particles, const char *file,
                             sd_diag *diag) {
  size_t np = pairs->set.n;
  if (np == 0)
    return 0;
  const sd_field *idf = sd_field_set_find(particles, "id");
  if (!idf || idf->type != SLSDEM_FIELD_INT64) {
    sd_diag_error(diag, (sd_mark){file, 0, 0}, NULL, NULL,
                  "cannot restore pairs: the particle store has no int64 'id' field");
    return SLSDEM_ERR_INVALID;
  }
  size_t n = particles->n;
  id_row *map = malloc((n ? n : 1) * sizeof *map);
  if (!map) {
    sd_diag_error(diag, (sd_mark){file, 0, 0}, NULL, NULL, "out of memory restoring pairs");
    return SLSDEM_ERR_NOMEM;
  }
  const int64_t *id = idf->data[0];
  for (size_t i = 0; i < n; i++)
    map[i] = (id_row){id[i], i};
  qsort(map, n, sizeof *map, cmp_id_row);
  int rc = 0;
  for (size_t k = 0; k < np && !rc; k++) {
    const id_row *a = find_id(map, n, pairs->gid_lo[k]), *b = find_id(map, n, pairs->gid_hi[k]);
    if (!a || !b) {
      sd_diag_error(diag, (sd_mark){file, 0, 0}, NULL, NULL,
                    "checkpoint pair %zu names particle id %" PRId64
                    ", which the checkpoint does not hold",
                    k, !a ? pairs->gid_lo[k] : pairs->gid_hi[k]);
      rc = SLSDEM_ERR_INVALID;
    } else
      pairs->list[k] = (slsdem_pair){(slsdem_index)a->row, (slsdem_index)b->row};
  }
  free(map);
  return rc;
}

static int read_blobs(hid_t file, const char *path, sd_blob **out, size_t *n_out, sd_diag *diag) {
  uint64_t n = 0;
  hid_t g = H5Gopen2(file, "blobs", H5P_DEFAULT);
  if (g < 0 || sd_h5_read_attr_uint64(g, "n", &n) < 0) {
    sd_h5_error(diag, path, NULL, "checkpoint has no readable /blobs group");
    sd_h5_close(&g);
    return SLSDEM_ERR_IO;
  }
  sd_blob *b = calloc(n ? n : 1, sizeof *b);
  if (!b) {
    sd_h5_close(&g);
    sd_diag_error(diag, (sd_mark){path, 0, 0}, NULL, NULL, "out of memory reading blobs");
    return SLSDEM_ERR_NOMEM;
  }
  int rc = 0;
  for (size_t k = 0; k < n && !rc; k++) {
    char name[32];
    snprintf(name, sizeof name, "%06zu", k);
    hid_t ds = H5Dopen2(g, name, H5P_DEFAULT), space = H5I_INVALID_HID;
    hsize_t dim = 0;
    rc = SLSDEM_ERR_IO;
    if (ds >= 0 && (space = H5Dget_space(ds)) >= 0 && H5Sget_simple_extent_ndims(space) == 1 &&
        H5Sget_simple_extent_dims(space, &dim, NULL) == 1 &&
        sd_h5_read_attr_string(ds, "owner", &b[k].owner) == 0 &&
        sd_h5_read_attr_string(ds, "key", &b[k].key) == 0 &&
        (b[k].data = malloc(dim ? dim : 1)) != NULL &&
        (dim == 0 ||
         H5Dread(ds, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, b[k].data) >= 0)) {
      b[k].bytes = dim;
      rc = 0;
    } else
      sd_h5_error(diag, path, NULL, "cannot read checkpoint blob /blobs/%s", name);
    sd_h5_close(&space);
    sd_h5_close(&ds);
  }
  sd_h5_close(&g);
  if (rc) {
    sd_blobs_free(b, n);
    return rc;
  }
  *out = b;
  *n_out = n;
  return 0;
}

int sd_checkpoint_read(const char *path, double *time, int64_t *step, int64_t *next_id,
                       sd_field_set *particles, sd_pairs *pairs, sd_blob **blobs, size_t *n_blobs,
                       sd_diag *diag) {
  sd_h5_quiet();
  *blobs = NULL;
  *n_blobs = 0;
  sd_mark at = {path, 0, 0};
  hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) {
    sd_h5_error(diag, path, "check the --restart path", "cannot open the checkpoint file");
    return SLSDEM_ERR_IO;
  }
  hid_t gp = H5I_INVALID_HID, gpairs = H5I_INVALID_HID, gpf = H5I_INVALID_HID;
  int rc = 0;
  char *format = NULL;
  int64_t version = 0;
  if (sd_h5_read_attr_string(file, "format", &format) < 0 || strcmp(format, CHECKPOINT_FORMAT) ||
      sd_h5_read_attr_int64(file, "format_version", &version) < 0) {
    sd_h5_clear();
    sd_diag_error(diag, at, NULL, "give a file written by slsdem as a checkpoint",
                  "not an slsdem checkpoint (no format attribute '%s')", CHECKPOINT_FORMAT);
    rc = SLSDEM_ERR_INVALID;
    goto done;
  }
  if (version != CHECKPOINT_FORMAT_VERSION) {
    sd_diag_error(diag, at, NULL, NULL,
                  "checkpoint format version %" PRId64 " is not supported (this slsdem reads %d)",
                  version, CHECKPOINT_FORMAT_VERSION);
    rc = SLSDEM_ERR_INVALID;
    goto done;
  }
  double t;
  int64_t s, nid;
  uint64_t np = 0, npairs = 0;
  if (sd_h5_read_attr_double(file, "time", &t) < 0 || sd_h5_read_attr_int64(file, "step", &s) < 0 ||
      sd_h5_read_attr_int64(file, "next_id", &nid) < 0 ||
      (gp = H5Gopen2(file, "particles", H5P_DEFAULT)) < 0 ||
      sd_h5_read_attr_uint64(gp, "n", &np) < 0 ||
      (gpairs = H5Gopen2(file, "pairs", H5P_DEFAULT)) < 0 ||
      sd_h5_read_attr_uint64(gpairs, "n", &npairs) < 0 ||
      (gpf = H5Gopen2(gpairs, "fields", H5P_DEFAULT)) < 0) {
    sd_h5_error(diag, path, NULL, "checkpoint header or groups /particles, /pairs unreadable");
    rc = SLSDEM_ERR_IO;
    goto done;
  }
  /* Check everything before touching the caller's stores. */
  rc = check_set(gp, "particle", particles, np, path, diag);
  if (pairs) {
    int r2 = check_set(gpf, "pair", &pairs->set, npairs, path, diag);
    if (!rc)
      rc = r2;
  } else if (npairs > 0) {
    sd_diag_error(diag, at, NULL, NULL,
                  "checkpoint holds %" PRIu64 " pairs but no pair store was given", npairs);
    rc = SLSDEM_ERR_INVALID;
  }
  if (rc)
    goto done;
  rc = read_set(gp, "particle", particles, np, path, diag);
  if (!rc && pairs) {
    if (npairs > pairs->cap_list) {
      slsdem_pair *l = realloc(pairs->list, npairs * sizeof *l);
      if (l)
        pairs->list = l;
      int64_t *lo = realloc(pairs->gid_lo, npairs * sizeof *lo);
      if (lo)
        pairs->gid_lo = lo;
      int64_t *hi = realloc(pairs->gid_hi, npairs * sizeof *hi);
      if (hi)
        pairs->gid_hi = hi;
      if (!l || !lo || !hi) {
        sd_diag_error(diag, at, NULL, NULL, "out of memory restoring %" PRIu64 " pairs", npairs);
        rc = SLSDEM_ERR_NOMEM;
      } else
        pairs->cap_list = npairs;
    }
    if (!rc && (read_int64_dataset(gpairs, "gid_lo", pairs->gid_lo, npairs) < 0 ||
                read_int64_dataset(gpairs, "gid_hi", pairs->gid_hi, npairs) < 0)) {
      sd_h5_error(diag, path, NULL, "cannot read the pair keys /pairs/gid_lo, /pairs/gid_hi");
      rc = SLSDEM_ERR_IO;
    }
    if (!rc)
      rc = read_set(gpf, "pair", &pairs->set, npairs, path, diag);
    if (!rc)
      rc = rebuild_pair_rows(pairs, particles, path, diag);
  }
  if (!rc)
    rc = read_blobs(file, path, blobs, n_blobs, diag);
  if (!rc) {
    *time = t;
    *step = s;
    *next_id = nid;
  }
done:
  free(format);
  sd_h5_close(&gpf);
  sd_h5_close(&gpairs);
  sd_h5_close(&gp);
  if (H5Fclose(file) < 0 && !rc) {
    sd_h5_error(diag, path, NULL, "cannot close the checkpoint file");
    rc = SLSDEM_ERR_IO;
  }
  return rc;
}

void sd_blobs_free(sd_blob *b, size_t n) {
  if (!b)
    return;
  for (size_t k = 0; k < n; k++) {
    free(b[k].owner);
    free(b[k].key);
    free(b[k].data);
  }
  free(b);
}
