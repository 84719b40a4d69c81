/* Small HDF5 helpers shared by the output and checkpoint writers: error
 * reporting into sd_diag and typed attributes. Internal to the core.
 *
 * Every function returns 0 or -1 (HDF5 failed: the HDF5 error stack holds
 * why; sd_h5_error turns it into a diagnostic and clears it). Ownership:
 * strings returned by sd_h5_read_attr_string are malloc'd for the caller.
 */
#ifndef SD_H5UTIL_H
#define SD_H5UTIL_H

#include "diag.h"
#include "particles.h"
#include <hdf5.h>
#include <stdint.h>

/* Replaces HDF5's automatic printing of its error stack by a silent handler
 * that keeps the innermost message of the last failed call (we report
 * ourselves). Process-wide, as HDF5's error settings are. */
void sd_h5_quiet(void);

/* Writes the innermost message of the current HDF5 error stack, or else of
 * the last failed HDF5 call ("" when there is none), into buf, then forgets
 * both (sd_h5_clear). */
void sd_h5_last_error(char *buf, size_t len);

/* Forgets a failure that was expected (a probe that may fail). */
void sd_h5_clear(void);

/* Appends an error "FILE: error: WHAT" to diag, with the innermost HDF5
 * error message (if any) as detail, and clears the HDF5 error stack. */
void sd_h5_error(sd_diag *diag, const char *file, const char *hint, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* Closes a file written by the twin file driver and sets it to
 * H5I_INVALID_HID: 0, or SLSDEM_ERR_IO when HDF5's close or the driver's
 * commit at the close failed (sd_twin_close_failure), with "FILE: error:
 * cannot close WHAT" appended to diag when report is set. Either way the
 * driver's kept reason is cleared. */
int sd_h5_close_twin(hid_t *file, sd_diag *diag, int report, const char *path, const char *what);

/* Closes any valid id of any kind (file, group, dataset, space, type, attribute,
 * property list) and sets it to H5I_INVALID_HID. */
void sd_h5_close(hid_t *id);

/* Closes a dataset that was written into and sets it to H5I_INVALID_HID:
 * 0, or -1 when the close failed. HDF5 may write a dataset's data only when
 * it closes (from its sieve buffer), so a writer must check this close. */
int sd_h5_close_written(hid_t *ds);

/* A variable-length UTF-8 string type (close it with H5Tclose). */
hid_t sd_h5_string_type(void);

/* File and memory types of a field type. */
hid_t sd_h5_file_type(slsdem_field_type t);
hid_t sd_h5_mem_type(slsdem_field_type t);

/* Scalar attributes, created or overwritten. */
int sd_h5_attr_string(hid_t obj, const char *name, const char *value);
int sd_h5_attr_double(hid_t obj, const char *name, double value);
int sd_h5_attr_int64(hid_t obj, const char *name, int64_t value);
int sd_h5_attr_uint64(hid_t obj, const char *name, uint64_t value);

int sd_h5_read_attr_string(hid_t obj, const char *name, char **value);
int sd_h5_read_attr_double(hid_t obj, const char *name, double *value);
int sd_h5_read_attr_int64(hid_t obj, const char *name, int64_t *value);
int sd_h5_read_attr_uint64(hid_t obj, const char *name, uint64_t *value);

/* A scalar string dataset. */
int sd_h5_string_dataset(hid_t loc, const char *name, const char *text);

/* 1 when name is usable as one HDF5 link name (not empty, no '/', not "." ). */
int sd_h5_name_ok(const char *name);

#endif
