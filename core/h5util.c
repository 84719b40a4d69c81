/* HDF5 helpers: quiet error stack, errors into sd_diag, typed attributes. */
#include "h5util.h"

#include "twin_file_driver.h"
#include <slsdem/errors.h>

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct walk_state {
  char *buf;
  size_t len;
  int done;
} walk_state;

/* Keeps the innermost (first, walking upward) message: it says what really failed. */
static herr_t walk_cb(unsigned n, const H5E_error2_t *e, void *data) {
  (void)n;
  walk_state *w = data;
  if (w->done)
    return 0;
  char minor[128] = "";
  if (H5Eget_msg(e->min_num, NULL, minor, sizeof minor) < 0)
    minor[0] = '\0';
  snprintf(w->buf, w->len, "HDF5: %s%s%s%s", e->desc ? e->desc : "", minor[0] ? " (" : "", minor,
           minor[0] ? ")" : "");
  w->done = 1;
  return 0;
}

/* The message of the last failed HDF5 call. HDF5 clears its error stack at the
 * start of every API call, so the cleanup after a failure (closing ids) would
 * lose it; the automatic error handler keeps a copy instead of printing. */
static _Thread_local char last_failure[512];

static herr_t capture_failure(hid_t stack, void *data) {
  (void)data;
  walk_state w = {last_failure, sizeof last_failure, 0};
  H5Ewalk2(stack, H5E_WALK_UPWARD, walk_cb, &w);
  return 0;
}

void sd_h5_quiet(void) {
  H5Eset_auto2(H5E_DEFAULT, capture_failure, NULL);
  last_failure[0] = '\0';
}

void sd_h5_clear(void) {
  H5Eclear2(H5E_DEFAULT);
  last_failure[0] = '\0';
}

void sd_h5_last_error(char *buf, size_t len) {
  buf[0] = '\0';
  walk_state w = {buf, len, 0};
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, walk_cb, &w);
  if (!buf[0])
    snprintf(buf, len, "%s", last_failure);
  sd_h5_clear();
}

void sd_h5_error(sd_diag *diag, const char *file, const char *hint, const char *fmt, ...) {
  char msg[768], detail[768];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  sd_h5_last_error(detail, sizeof detail);
  if (diag)
    sd_diag_error(diag, (sd_mark){file, 0, 0}, detail[0] ? detail : NULL, hint, "%s", msg);
}

void sd_h5_close(hid_t *id) {
  if (*id < 0)
    return;
  switch (H5Iget_type(*id)) {
  case H5I_FILE:
    H5Fclose(*id);
    break;
  case H5I_GROUP:
    H5Gclose(*id);
    break;
  case H5I_DATASET:
    H5Dclose(*id);
    break;
  case H5I_DATASPACE:
    H5Sclose(*id);
    break;
  case H5I_DATATYPE:
    H5Tclose(*id);
    break;
  case H5I_ATTR:
    H5Aclose(*id);
    break;
  case H5I_GENPROP_LST:
    H5Pclose(*id);
    break;
  default:
    break;
  }
  *id = H5I_INVALID_HID;
}

hid_t sd_h5_string_type(void) {
  hid_t t = H5Tcopy(H5T_C_S1);
  if (t < 0)
    return t;
  if (H5Tset_size(t, H5T_VARIABLE) < 0 || H5Tset_cset(t, H5T_CSET_UTF8) < 0) {
    H5Tclose(t);
    return H5I_INVALID_HID;
  }
  return t;
}

hid_t sd_h5_file_type(slsdem_field_type t) {
  switch (t) {
  case SLSDEM_FIELD_REAL:
    return H5T_IEEE_F64LE;
  case SLSDEM_FIELD_INT32:
    return H5T_STD_I32LE;
  case SLSDEM_FIELD_INT64:
    return H5T_STD_I64LE;
  }
  return H5I_INVALID_HID;
}

hid_t sd_h5_mem_type(slsdem_field_type t) {
  switch (t) {
  case SLSDEM_FIELD_REAL:
    return H5T_NATIVE_DOUBLE;
  case SLSDEM_FIELD_INT32:
    return H5T_NATIVE_INT32;
  case SLSDEM_FIELD_INT64:
    return H5T_NATIVE_INT64;
  }
  return H5I_INVALID_HID;
}

/* Writes a scalar attribute of file type ftype from memory type mtype. */
static int attr_write(hid_t obj, const char *name, hid_t ftype, hid_t mtype, const void *value) {
  int rc = -1;
  hid_t space = H5I_INVALID_HID, attr = H5I_INVALID_HID;
  htri_t exists = H5Aexists(obj, name);
  if (exists < 0)
    return -1;
  if (exists) {
    /* Same scalar attribute again (a frame count, the completed flag): write in place
     * when the stored type is of the same class, so the object header does not churn. */
    attr = H5Aopen(obj, name, H5P_DEFAULT);
    hid_t t = attr >= 0 ? H5Aget_type(attr) : H5I_INVALID_HID;
    int same = t >= 0 && H5Tget_class(t) == H5Tget_class(ftype) &&
               H5Tget_size(t) == H5Tget_size(ftype) &&
               (H5Tget_class(t) != H5T_STRING || H5Tis_variable_str(t) > 0);
    sd_h5_close(&t);
    if (same) {
      rc = H5Awrite(attr, mtype, value) < 0 ? -1 : 0;
      sd_h5_close(&attr);
      return rc;
    }
    sd_h5_close(&attr);
    if (H5Adelete(obj, name) < 0)
      return -1;
  }
  space = H5Screate(H5S_SCALAR);
  if (space < 0)
    goto done;
  attr = H5Acreate2(obj, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0)
    goto done;
  if (H5Awrite(attr, mtype, value) < 0)
    goto done;
  rc = 0;
done:
  sd_h5_close(&attr);
  sd_h5_close(&space);
  return rc;
}

int sd_h5_attr_string(hid_t obj, const char *name, const char *value) {
  hid_t t = sd_h5_string_type();
  if (t < 0)
    return -1;
  const char *v = value ? value : "";
  int rc = attr_write(obj, name, t, t, &v);
  H5Tclose(t);
  return rc;
}

int sd_h5_attr_double(hid_t obj, const char *name, double value) {
  return attr_write(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}
int sd_h5_attr_int64(hid_t obj, const char *name, int64_t value) {
  return attr_write(obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}
int sd_h5_attr_uint64(hid_t obj, const char *name, uint64_t value) {
  return attr_write(obj, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &value);
}

static int attr_read(hid_t obj, const char *name, hid_t mtype, void *value) {
  hid_t attr = H5Aopen(obj, name, H5P_DEFAULT);
  if (attr < 0)
    return -1;
  int rc = H5Aread(attr, mtype, value) < 0 ? -1 : 0;
  H5Aclose(attr);
  return rc;
}

int sd_h5_read_attr_double(hid_t obj, const char *name, double *value) {
  return attr_read(obj, name, H5T_NATIVE_DOUBLE, value);
}
int sd_h5_read_attr_int64(hid_t obj, const char *name, int64_t *value) {
  return attr_read(obj, name, H5T_NATIVE_INT64, value);
}
int sd_h5_read_attr_uint64(hid_t obj, const char *name, uint64_t *value) {
  return attr_read(obj, name, H5T_NATIVE_UINT64, value);
}

int sd_h5_read_attr_string(hid_t obj, const char *name, char **value) {
  *value = NULL;
  hid_t t = sd_h5_string_type();
  if (t < 0)
    return -1;
  char *v = NULL;
  int rc = attr_read(obj, name, t, &v);
  H5Tclose(t);
  if (rc)
    return rc;
  *value = strdup(v ? v : "");
  H5free_memory(v);
  return *value ? 0 : -1;
}

int sd_h5_close_written(hid_t *ds) {
  int rc = *ds >= 0 && H5Dclose(*ds) < 0 ? -1 : 0;
  *ds = H5I_INVALID_HID;
  return rc;
}

int sd_h5_string_dataset(hid_t loc, const char *name, const char *text) {
  int rc = -1;
  hid_t t = sd_h5_string_type(), space = H5Screate(H5S_SCALAR), ds = H5I_INVALID_HID;
  const char *v = text ? text : "";
  if (t < 0 || space < 0)
    goto done;
  ds = H5Dcreate2(loc, name, t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds < 0 || H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) < 0)
    goto done;
  rc = sd_h5_close_written(&ds);
done:
  sd_h5_close(&ds);
  sd_h5_close(&space);
  sd_h5_close(&t);
  return rc;
}

int sd_h5_name_ok(const char *name) {
  return name && name[0] && !strchr(name, '/') && strcmp(name, ".") != 0;
}

int sd_h5_close_twin(hid_t *file, sd_diag *diag, int report, const char *path, const char *what) {
  const int closed = *file >= 0 ? H5Fclose(*file) : 0;
  *file = H5I_INVALID_HID;
  char why[1200];
  const int commit_failed = sd_twin_close_failure(why, sizeof why);
  if (closed >= 0 && !commit_failed)
    return 0;
  if (report && closed < 0)
    sd_h5_error(diag, path, NULL, "cannot close %s", what);
  else if (report)
    sd_diag_error(diag, (sd_mark){path, 0, 0}, why, NULL, "cannot close %s", what);
  else
    sd_h5_clear();
  return SLSDEM_ERR_IO;
}
