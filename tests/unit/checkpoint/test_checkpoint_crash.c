/* A writer killed while writing a checkpoint never costs the previous one:
 * the child writes checkpoint A, then dies (SIGKILL) in the middle of writing
 * checkpoint B over it, at each stage of the write in turn (test hook) and at
 * an arbitrary moment of a large write (killed by the parent). The file at
 * path must then read back as A bit for bit (or as B, once B was renamed).
 * And a write whose file events fail, one at a time, reports it and keeps A. */
#include "ckpt_test_state.h"
#include "twin_file_driver.h"

#include <signal.h>
#include <sys/wait.h>

typedef struct kill_at {
  const char *stage;
  int fd; /* >= 0: tell the parent the stage was reached instead of dying */
} kill_at;

static void hook(const char *stage, void *user) {
  kill_at *k = user;
  if (strcmp(stage, k->stage) != 0)
    return;
  if (k->fd >= 0) {
    unsigned char b = 1;
    if (write(k->fd, &b, 1) != 1)
      _exit(21);
    return;
  }
  raise(SIGKILL);
}

static void write_state(const char *path, state *s, int64_t step) {
  sd_diag diag = {0};
  if (sd_checkpoint_write(path, (double)step, step, step * 10, &s->p.set, &s->pairs, test_blobs, 3,
                          &diag) != 0)
    _exit(20);
  sd_diag_free(&diag);
}

/* Child: A (n_a particles) then B (n_b) with the hook armed. */
static void child(const char *path, const char *stage, int fd, size_t n_a, size_t n_b) {
  state a, b;
  state_init(&a);
  state_fill(&a, n_a, n_a, 1);
  write_state(path, &a, 1);
  state_init(&b);
  state_fill(&b, n_b, n_b, 2);
  kill_at k = {stage, fd};
  sd_checkpoint_set_test_hook(hook, &k);
  write_state(path, &b, 2);
  _exit(0);
}

/* Reads path and compares it with the A or B state the child wrote. */
static int64_t check_restored(const char *path, size_t n_a, size_t n_b) {
  state r;
  state_init(&r);
  double t;
  int64_t s = -1, nid;
  sd_blob *bl = NULL;
  size_t nb = 0;
  sd_diag diag = {0};
  CHECK(sd_checkpoint_read(path, &t, &s, &nid, &r.p.set, &r.pairs, &bl, &nb, &diag) == 0);
  if (diag.errors)
    fprintf(stderr, "%s", diag.text);
  CHECK(s == 1 || s == 2);
  state want;
  state_init(&want);
  state_fill(&want, s == 2 ? n_b : n_a, s == 2 ? n_b : n_a, (uint64_t)s);
  CHECK(state_same(&want, &r));
  CHECK(t == (double)s && nid == 10 * s);
  CHECK(blobs_same(bl, nb));
  sd_blobs_free(bl, nb);
  sd_diag_free(&diag);
  state_free(&want);
  state_free(&r);
  return s;
}

static void kill_at_stage(const char *dir, const char *stage, int64_t want_step) {
  char *path = tu_path(dir, "run.ckpt.h5");
  fflush(NULL);
  pid_t pid = fork();
  if (pid == 0)
    child(path, stage, -1, 200, 300);
  int status = 0;
  waitpid(pid, &status, 0);
  CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  CHECK(check_restored(path, 200, 300) == want_step);
  unlink(path);
  free(path);
}

/* The parent kills the child right after B's temp file is created: the kill
 * lands somewhere inside a write of ~40 MB. */
static void kill_during_large_write(const char *dir) {
  enum { N_A = 100, N_B = 200000 };
  char *path = tu_path(dir, "big.ckpt.h5");
  int from_child, to_parent;
  pid_t pid = tu_fork_piped(&from_child, &to_parent);
  CHECK(pid >= 0);
  if (pid == 0)
    child(path, "created", to_parent, N_A, N_B);
  unsigned char b;
  CHECK(read(from_child, &b, 1) == 1);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  close(from_child);
  int64_t s = check_restored(path, N_A, N_B);
  printf("killed during a large write: the checkpoint of step %lld survived\n", (long long)s);
  free(path);
}

/* The file events of a checkpoint write until its flush (test hook). */
static void count_until_flushed(const char *stage, void *user) {
  if (strcmp(stage, "flushed") == 0)
    *(long *)user = sd_twin_fault_arm(-1, 0);
}

/* Each file event of writing B up to its last flush fails in turn (EIO, as
 * a full disk would): the write must say so, leave no temporary file, and
 * path must still read back as A; past them B is written. The events of
 * HDF5's close itself (it shortens the file to its allocation) are left out:
 * HDF5 1.10 leaves a file whose close failed half torn down, and crashes
 * when it closes it again at exit. The writer flushes first, so that close
 * has as little as possible to do. */
static void fail_each_event(const char *dir) {
  enum { N_A = 200, N_B = 300 };
  char *path = tu_path(dir, "fail.ckpt.h5"), *tmp = tu_path(dir, "fail.ckpt.h5.tmp");
  state a, b;
  state_init(&a);
  state_fill(&a, N_A, N_A, 1);
  state_init(&b);
  state_fill(&b, N_B, N_B, 2);
  sd_diag diag = {0};
  long until_flushed = -1;
  sd_twin_fault_arm(-1, 0);
  sd_checkpoint_set_test_hook(count_until_flushed, &until_flushed);
  CHECK(sd_checkpoint_write(path, 2.0, 2, 20, &b.p.set, &b.pairs, test_blobs, 3, &diag) == 0);
  sd_checkpoint_set_test_hook(NULL, NULL);
  long in_close = sd_twin_fault_arm(-1, 0);
  CHECK(until_flushed > 0);
  int refused = 0;
  for (long n = 0; n < until_flushed; n++) {
    CHECK(sd_checkpoint_write(path, 1.0, 1, 10, &a.p.set, &a.pairs, test_blobs, 3, &diag) == 0);
    sd_diag_free(&diag);
    sd_twin_fault_arm(n, SD_TWIN_FAULT_FAIL);
    int rc = sd_checkpoint_write(path, 2.0, 2, 20, &b.p.set, &b.pairs, test_blobs, 3, &diag);
    sd_twin_fault_arm(-1, 0);
    refused += rc != 0;
    CHECK(rc != 0 && diag.text && strstr(diag.text, "fail.ckpt.h5"));
    CHECK(!tu_exists(tmp));
    CHECK(check_restored(path, N_A, N_B) == 1);
    sd_diag_free(&diag);
  }
  printf("failing each of the %ld file events of a checkpoint write up to its flush: %d "
         "refused, the previous checkpoint kept every time (%ld events of the close not "
         "failed)\n",
         until_flushed, refused, in_close);
  state_free(&a);
  state_free(&b);
  unlink(path);
  free(path);
  free(tmp);
}

int main(void) {
  char *dir = tu_scratch_dir("checkpoint_crash");
  blobs_init(42);
  const char *before_rename[] = {"created", "particles", "pairs", "blobs", "closed"};
  for (size_t k = 0; k < sizeof before_rename / sizeof *before_rename; k++)
    kill_at_stage(dir, before_rename[k], 1);
  kill_at_stage(dir, "renamed", 2);
  kill_during_large_write(dir);
  fail_each_event(dir);
  tu_remove_dir(dir);
  free(dir);
  return sd_test_finish("unit_checkpoint_crash");
}
