/* Checkpoints: the complete state of a run in one HDF5 file, restorable bit
 * for bit (time, step, next particle id, every CHECKPOINT-flagged particle and
 * pair field, the pair keys and opaque blobs of module-global state).
 * Layout: docs/output.md.
 *
 * Crash safety: sd_checkpoint_write writes path + ".tmp" in the same
 * directory, fsyncs it and renames it over path (then fsyncs the directory),
 * so a run killed at any moment keeps its last complete checkpoint at path.
 *
 * Ownership: write only reads its arguments. read fills the caller's stores
 * and allocates the blobs (free them with sd_blobs_free). HDF5's automatic
 * error printing is switched off; errors come back through sd_diag, naming
 * the file and what failed or differs.
 */
#ifndef SD_CHECKPOINT_H
#define SD_CHECKPOINT_H

#include "diag.h"
#include "pairs.h"
#include "particles.h"
#include <stddef.h>
#include <stdint.h>

/* Opaque state saved for an owner ("core" or a module name) under a key. */
typedef struct sd_blob {
  char *owner;
  char *key;
  void *data; /* malloc'd by sd_checkpoint_read, never NULL there (even for 0 bytes) */
  size_t bytes;
} sd_blob;

/* Writes a checkpoint. pairs may be NULL (no pairs). Every blob needs a
 * non-NULL owner and key; data may be NULL when bytes is 0.
 * 0, or an SLSDEM_ERR_* code with an error in diag (path is then untouched). */
int sd_checkpoint_write(const char *path, double time, int64_t step, int64_t next_id,
                        const sd_field_set *particles, const sd_pairs *pairs, const sd_blob *blobs,
                        size_t n_blobs, sd_diag *diag);

/* Restores a checkpoint into stores that already have their fields registered
 * (the same pipeline). The file is checked first: every CHECKPOINT-flagged
 * field of particles and pairs must be in the file with the same type and
 * component count, and the file may hold no checkpointed field the stores
 * lack; each difference is an error naming the field, and the stores are then
 * left untouched. Then the stores are resized to the saved row counts, every
 * CHECKPOINT-flagged field is filled (every other field gets its initial value
 * in every row), the pair keys gid_lo/gid_hi are restored and pairs->list is
 * rebuilt from them (local rows of the restored particles, found by id).
 * pairs may be NULL only when the checkpoint holds no pairs.
 * *blobs and *n_blobs receive the saved blobs in their saved order.
 * 0, or an SLSDEM_ERR_* code with every problem in diag. */
int sd_checkpoint_read(const char *path, double *time, int64_t *step, int64_t *next_id,
                       sd_field_set *particles, sd_pairs *pairs, sd_blob **blobs, size_t *n_blobs,
                       sd_diag *diag);

void sd_blobs_free(sd_blob *b, size_t n);

/* For crash tests only: called at stages of sd_checkpoint_write ("created",
 * "particles", "pairs", "blobs", "flushed", "closed", "renamed"). NULL
 * removes it.
 * Process-global; not for use from several threads. */
typedef void (*sd_checkpoint_hook)(const char *stage, void *user);
void sd_checkpoint_set_test_hook(sd_checkpoint_hook hook, void *user);

#endif
