/* Crash-safe file replacement: write a temporary file in the target's
 * directory, fsync it, rename() it over the target, fsync the directory.
 * A reader (or a restarted run) then sees either the old complete file or the
 * new complete file, never a torn one, even when the writer is killed.
 *
 * Errors: return 0 or SLSDEM_ERR_IO / SLSDEM_ERR_NOMEM with a sentence naming
 * the file and the failing step (with strerror) in why.
 */
#ifndef SD_ATOMIC_FILE_H
#define SD_ATOMIC_FILE_H

#include <stddef.h>

/* Replaces path by a file holding data[0..len) (temp name: path + ".tmp"). */
int sd_atomic_write(const char *path, const void *data, size_t len, char *why, size_t why_len);

/* The same without the two fsyncs: a reader, or a run restarted after this
 * process died, still sees the old or the new file whole, but a crash of the
 * machine may lose either. For files rewritten often whose data is not
 * fsynced either (the XDMF sidecar during a run). */
int sd_atomic_replace(const char *path, const void *data, size_t len, char *why, size_t why_len);

/* Makes a finished file durable and moves it into place: fsync(tmp),
 * rename(tmp, path), fsync(directory of path). Used for files written by
 * another library (HDF5) under a temporary name. */
int sd_atomic_commit(const char *tmp, const char *path, char *why, size_t why_len);

/* fsync of a file by name (opened read-only). */
int sd_fsync_path(const char *path, char *why, size_t why_len);

/* fsync of the directory holding path, so a rename or unlink in it is durable. */
int sd_fsync_parent_dir(const char *path, char *why, size_t why_len);

/* Returns a malloc'd a + b (NULL when out of memory). */
char *sd_path_concat(const char *a, const char *b);

#endif
