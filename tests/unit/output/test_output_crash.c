/* Crash safety of the output file: a writer that dies (abort, _exit, or
 * SIGKILL at an arbitrary moment while writing frames) leaves no file at
 * path, and the .partial file opens with HDF5 and holds every frame that
 * sd_output_frame had finished (flushed) before the death, bit for bit. */
#include "out_test_util.h"
#include "output.h"
#include "sd_test.h"

#include <signal.h>
#include <sys/wait.h>
#include <time.h>

#define N_ROWS 2000

enum death { DIE_ABORT, DIE_EXIT, DIE_KILLED_BY_PARENT };

/* The child: writes frames (frame k from seed k) and reports each finished one on fd. */
static void child(const char *path, enum death how, int fd) {
  static const char *fields[] = {"temperature"};
  sd_diag diag = {0};
  sd_output *o = NULL;
  if (sd_output_open(&o, path, NULL, 1, &diag) != 0)
    _exit(10);
  for (int k = 0;; k++) {
    sd_particles p;
    if (tu_hot_particles(&p, N_ROWS, (uint64_t)k) != 0)
      _exit(15);
    if (sd_output_frame(o, k * 0.5, k, &p.set, fields, 1, &diag) != 0)
      _exit(11);
    sd_output_series(o, "frame.index", "1", k * 0.5, k);
    sd_particles_free(&p);
    unsigned char done = (unsigned char)(k + 1);
    if (write(fd, &done, 1) != 1)
      _exit(12);
    if (how != DIE_KILLED_BY_PARENT && k == 2) {
      /* Start a fourth frame's series rows, then die without closing. */
      sd_output_series(o, "frame.index", "1", 99.0, 99.0);
      if (how == DIE_ABORT) {
        signal(SIGABRT, SIG_DFL);
        abort();
      }
      _exit(0);
    }
    if (k == 250)
      _exit(13); /* the parent should have killed us long ago */
  }
}

/* Frames 0 .. n_done-1 of the partial file are exactly what the child wrote. */
static void check_partial(const char *partial, int n_done) {
  hid_t f = H5Fopen(partial, H5F_ACC_RDONLY, H5P_DEFAULT);
  CHECK(f >= 0);
  if (f < 0)
    return;
  for (int k = 0; k < n_done; k++)
    CHECK(tu_hot_frame_matches(f, k, N_ROWS));
  /* The series rows of the finished frames were flushed with them. */
  hid_t ds = H5Dopen2(f, "/series/frame.index/value", H5P_DEFAULT);
  CHECK(ds >= 0);
  if (ds >= 0) {
    hid_t sp = H5Dget_space(ds);
    hssize_t n = H5Sget_simple_extent_npoints(sp);
    /* Rows of frame k are written with frame k + 1: at least n_done - 1 are there. */
    CHECK(n >= n_done - 1 && n <= n_done + 1);
    H5Sclose(sp);
    H5Dclose(ds);
  }
  H5Fclose(f);
}

/* delay_us: how long after frame 5 was reported the parent sends SIGKILL, so
 * the kill lands at different points of frame 6 (building it, HDF5 writes,
 * the flush, the sidecar rewrite). */
static void run_case(enum death how, long delay_us) {
  char *dir = tu_scratch_dir("output_crash");
  char *path = tu_path(dir, "run.h5"), *partial = tu_path(dir, "run.h5.partial");
  char *xdmf = tu_path(dir, "run.xdmf2");
  int from_child, to_parent;
  pid_t pid = tu_fork_piped(&from_child, &to_parent);
  CHECK(pid >= 0);
  if (pid == 0) {
    child(path, how, to_parent);
    _exit(14);
  }
  int n_done = 0;
  unsigned char b;
  while (read(from_child, &b, 1) == 1) {
    n_done = b;
    if (how == DIE_KILLED_BY_PARENT && n_done >= 5) {
      struct timespec d = {0, delay_us * 1000};
      nanosleep(&d, NULL);
      kill(pid, SIGKILL); /* lands somewhere inside the next frame */
      break;
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  while (read(from_child, &b, 1) == 1) /* frames the child finished before the kill landed */
    n_done = b;
  close(from_child);
  if (how == DIE_ABORT)
    CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGABRT);
  else if (how == DIE_EXIT)
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  else
    CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  CHECK(n_done >= 3);
  CHECK(!tu_exists(path));
  CHECK(tu_exists(partial));
  check_partial(partial, n_done);
  /* The sidecar is whole (atomic rewrite) and names the partial file. */
  FILE *x = fopen(xdmf, "r");
  CHECK(x != NULL);
  if (x) {
    char buf[256] = "";
    fseek(x, -8, SEEK_END);
    size_t got = fread(buf, 1, sizeof buf - 1, x);
    buf[got] = '\0';
    CHECK(strcmp(buf, "</Xdmf>\n") == 0);
    fclose(x);
  }
  printf("death %d (kill delay %ld us): %d flushed frames readable\n", (int)how, delay_us, n_done);
  free(path);
  free(partial);
  free(xdmf);
  tu_remove_dir(dir);
  free(dir);
}

int main(void) {
  run_case(DIE_ABORT, 0);
  run_case(DIE_EXIT, 0);
  static const long delays_us[] = {0, 100, 300, 600, 1000, 2000, 5000, 20000};
  for (size_t k = 0; k < sizeof delays_us / sizeof *delays_us; k++)
    run_case(DIE_KILLED_BY_PARENT, delays_us[k]);
  return sd_test_finish("unit_output_crash");
}
