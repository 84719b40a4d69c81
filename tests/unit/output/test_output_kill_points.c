/* Crash safety of the output file at every kill point of a frame: a writer
 * that has finished five frames is killed (SIGKILL) before each file event
 * of the sixth frame in turn (each write, truncation, link, rename and copy
 * of the twin file driver), and again halfway through each write (a torn
 * write). After each death the .partial file must open with HDF5's default
 * driver and hold five or six complete frames, bit for bit, with a /frames
 * count that matches its groups.
 *
 * Both ways the driver commits (exchanging two names, or a hard link renamed
 * over the name) are swept. The same sweep with the driver forced to write
 * the file in place (what HDF5's sec2 driver does) must find kill points
 * that leave the file unreadable or inconsistent: this shows the sweep can
 * see the failure the twins prevent. Finally, a completed and an aborted run leave exactly
 * the files they promise (no twin left behind), and a writer whose file is
 * removed under it reports it and exits cleanly. */
#include "out_test_util.h"
#include "output.h"
#include "sd_test.h"
#include "twin_file_driver.h"

#include <dirent.h>
#include <signal.h>
#include <sys/wait.h>

#define N_ROWS 600
#define N_BEFORE 5 /* frames finished before the armed frame */

/* In a child: opens the output at path in the given mode and writes frames
 * 0 .. N_BEFORE from seeds 0 .. N_BEFORE, each after a series row, the last
 * one with event arm_at armed to go wrong as how says. Returns the last
 * frame's result; *o is left open. */
static int write_armed_frames(const char *path, sd_twin_mode mode, long arm_at, int how,
                              sd_output **o, sd_diag *diag) {
  static const char *fields[] = {"temperature"};
  sd_twin_force_mode(mode);
  if (sd_output_open(o, path, NULL, 0, diag) != 0)
    _exit(10);
  int rc = 0;
  for (int k = 0; k <= N_BEFORE; k++) {
    sd_particles p;
    if (tu_hot_particles(&p, N_ROWS, (uint64_t)k) != 0)
      _exit(13);
    sd_output_series(*o, "frame.index", "1", k * 0.5, k);
    if (k == N_BEFORE)
      sd_twin_fault_arm(arm_at, how);
    rc = sd_output_frame(*o, k * 0.5, k, &p.set, fields, 1, diag);
    sd_particles_free(&p);
    if (rc && k < N_BEFORE)
      _exit(11);
  }
  return rc;
}

/* The child of a kill sweep: if it lives, it sends the number of events the
 * armed frame took and exits without closing the file. */
static void child(const char *path, long arm_at, int torn, sd_twin_mode mode, int fd) {
  sd_diag diag = {0};
  sd_output *o = NULL;
  if (write_armed_frames(path, mode, arm_at, torn ? SD_TWIN_FAULT_TEAR : SD_TWIN_FAULT_KILL, &o,
                         &diag) != 0)
    _exit(11);
  long events = sd_twin_fault_arm(-1, 0);
  if (write(fd, &events, sizeof events) != (ssize_t)sizeof events)
    _exit(12);
  _exit(0);
}

/* Number of complete frames in the file (each compared bit for bit with
 * what the child wrote), or -1 when the file does not open, a frame is
 * damaged, /frames@count disagrees with the groups, or the series does not
 * hold one row per frame (or one more, with extra_row_ok). Quiet: failures are
 * expected in single mode. */
static int complete_frames(const char *partial, int extra_row_ok) {
  hid_t f = H5Fopen(partial, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    return -1;
  int ok = 1;
  int64_t count = -1;
  hid_t frames = H5Gopen2(f, "/frames", H5P_DEFAULT);
  H5G_info_t gi;
  if (frames < 0 || H5Gget_info(frames, &gi) < 0)
    ok = 0;
  else {
    hid_t a = H5Aopen(frames, "count", H5P_DEFAULT);
    if (a < 0 || H5Aread(a, H5T_NATIVE_INT64, &count) < 0 || count != (int64_t)gi.nlinks)
      ok = 0;
    if (a >= 0)
      H5Aclose(a);
  }
  if (frames >= 0)
    H5Gclose(frames);
  for (int k = 0; ok && k < count; k++)
    ok = tu_hot_frame_matches(f, k, N_ROWS);
  /* The series rows given before each finished frame were flushed with it. */
  hid_t ds = ok ? H5Dopen2(f, "/series/frame.index/value", H5P_DEFAULT) : H5I_INVALID_HID;
  if (ok) {
    double v[N_BEFORE + 2];
    hid_t sp = ds >= 0 ? H5Dget_space(ds) : H5I_INVALID_HID;
    hssize_t n = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    ok = (n == count || (extra_row_ok && n == count + 1)) && n <= N_BEFORE + 2 &&
         H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0;
    for (hssize_t k = 0; ok && k < n; k++)
      ok = v[k] == (double)k;
    if (sp >= 0)
      H5Sclose(sp);
  }
  if (ds >= 0)
    H5Dclose(ds);
  H5Fclose(f);
  H5Eclear2(H5E_DEFAULT);
  return ok ? (int)count : -1;
}

typedef struct sweep {
  int points;     /* kill points tried */
  int unreadable; /* of them, files that failed complete_frames */
  int with_sixth; /* files that hold the armed frame too */
  long events;    /* file events of the armed frame */
} sweep;

static sweep run_sweep(sd_twin_mode mode, int torn) {
  sweep s = {0, 0, 0, -1};
  char *dir = tu_scratch_dir("output_kill");
  char *path = tu_path(dir, "run.h5"), *partial = tu_path(dir, "run.h5.partial");
  for (long n = 0;; n++) {
    int from_child, to_parent;
    pid_t pid = tu_fork_piped(&from_child, &to_parent);
    CHECK(pid >= 0);
    if (pid == 0)
      child(path, n, torn, mode, to_parent);
    long events = -1;
    ssize_t got = read(from_child, &events, sizeof events);
    close(from_child);
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFEXITED(status)) { /* lived: n is past the frame's last event */
      CHECK(WEXITSTATUS(status) == 0 && got == (ssize_t)sizeof events);
      CHECK(events == n); /* every event before n was a kill point */
      s.events = events;
      break;
    }
    CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    s.points++;
    int frames = complete_frames(partial, 0);
    if (frames < 0)
      s.unreadable++;
    else {
      CHECK(frames == N_BEFORE || frames == N_BEFORE + 1);
      s.with_sixth += frames == N_BEFORE + 1;
    }
    if (mode != SD_TWIN_IN_PLACE && frames < 0)
      fprintf(stderr, "mode %d, %s kill at event %ld: the partial file is damaged\n", (int)mode,
              torn ? "torn" : "clean", n);
    if (n > 100000) {
      CHECK(!"the armed frame never ended");
      break;
    }
  }
  free(path);
  free(partial);
  tu_remove_dir(dir);
  free(dir);
  return s;
}

/* Failing events (EIO) instead of deaths: a writer with five finished frames
 * has event n of the sixth frame and its early close fail, for every n. The
 * frame or the close must report the failure, and the .partial file must hold
 * five or six complete frames, six whenever the frame call succeeded. */
typedef struct fail_sweep {
  int points, frame_failed, close_failed, with_sixth, damaged;
} fail_sweep;

static fail_sweep run_fail_sweep(sd_twin_mode mode) {
  fail_sweep s = {0, 0, 0, 0, 0};
  char *dir = tu_scratch_dir("output_fail");
  char *path = tu_path(dir, "run.h5"), *partial = tu_path(dir, "run.h5.partial");
  for (long n = 0; n < 100000; n++) {
    int from_child, to_parent;
    pid_t pid = tu_fork_piped(&from_child, &to_parent);
    CHECK(pid >= 0);
    if (pid == 0) {
      sd_diag diag = {0};
      sd_output *o = NULL;
      int rc[2] = {write_armed_frames(path, mode, n, SD_TWIN_FAULT_FAIL, &o, &diag), 0};
      rc[1] = sd_output_close(o, 0, &diag);
      long report[3] = {rc[0] != 0, rc[1] != 0, sd_twin_fault_arm(-1, 0)};
      /* a failure is said, naming the file */
      if ((rc[0] || rc[1]) && (!diag.text || !strstr(diag.text, "run.h5.partial")))
        _exit(15);
      sd_diag_free(&diag);
      if (write(to_parent, report, sizeof report) != (ssize_t)sizeof report)
        _exit(12);
      _exit(0);
    }
    long report[3] = {0, 0, -1};
    ssize_t got = read(from_child, report, sizeof report);
    close(from_child);
    int status = 0;
    waitpid(pid, &status, 0);
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0 && got == (ssize_t)sizeof report);
    if (got != (ssize_t)sizeof report || report[2] <= n) /* no event n: past the last one */
      break;
    s.points++;
    s.frame_failed += report[0] != 0;
    s.close_failed += report[1] != 0;
    CHECK(report[0] || report[1]); /* every failure is reported */
    /* the row given before a frame that failed is written by the close */
    int frames = complete_frames(partial, report[0] != 0);
    if (frames < 0 || frames < N_BEFORE || (!report[0] && frames != N_BEFORE + 1)) {
      s.damaged++;
      fprintf(stderr, "mode %d, failed event %ld: %d complete frames (frame call %s)\n", (int)mode,
              n, frames, report[0] ? "failed" : "succeeded");
    }
    s.with_sixth += frames == N_BEFORE + 1;
  }
  free(path);
  free(partial);
  tu_remove_dir(dir);
  free(dir);
  return s;
}

/* Names in dir, sorted, joined by spaces. */
static void list_dir(const char *dir, char *out, size_t len) {
  struct dirent **e;
  int n = scandir(dir, &e, NULL, alphasort);
  out[0] = '\0';
  for (int k = 0; k < n; k++) {
    if (e[k]->d_name[0] != '.') {
      strncat(out, e[k]->d_name, len - strlen(out) - 2);
      strncat(out, " ", len - strlen(out) - 1);
    }
    free(e[k]);
  }
  free(e);
}

static void check_leftovers(void) {
  static const char *fields[] = {"temperature"};
  char *dir = tu_scratch_dir("output_leftovers");
  char *path = tu_path(dir, "run.h5"), *partial = tu_path(dir, "run.h5.partial"), names[512];
  for (int completed = 1; completed >= -1; completed--) {
    sd_diag diag = {0};
    sd_output *o = NULL;
    CHECK(sd_output_open(&o, path, NULL, 1, &diag) == 0);
    for (int k = 0; k < 3; k++) {
      sd_particles p;
      CHECK(tu_hot_particles(&p, N_ROWS, (uint64_t)k) == 0);
      sd_output_series(o, "frame.index", "1", k * 0.5, k);
      CHECK(sd_output_frame(o, k * 0.5, k, &p.set, fields, 1, &diag) == 0);
      sd_particles_free(&p);
    }
    list_dir(dir, names, sizeof names);
    /* The mode this directory allows (exchange on Linux's local file systems). */
    char why[300];
    sd_twin_mode mode = sd_twin_choose_mode(path, why, sizeof why);
    CHECK(strcmp(names, mode == SD_TWIN_EXCHANGE ? "run.h5.partial run.h5.partial.twin run.xdmf2 "
                        : mode == SD_TWIN_LINK
                            ? "run.h5.partial run.h5.partial.twin0 run.h5.partial.twin1 run.xdmf2 "
                            : "run.h5.partial run.xdmf2 ") == 0);
    if (completed >= 0)
      CHECK(sd_output_close(o, completed, &diag) == 0);
    else
      sd_output_abort(o);
    if (completed == 0)
      CHECK(complete_frames(partial, 0) == 3);
    list_dir(dir, names, sizeof names);
    printf("after %s: %s\n",
           completed == 1   ? "a completed close"
           : completed == 0 ? "an early close"
                            : "an abort",
           names);
    CHECK(strcmp(names, completed == 1   ? "run.h5 run.xdmf2 "
                        : completed == 0 ? "run.h5.partial run.xdmf2 "
                                         : "") == 0);
    if (completed == 1)
      CHECK(complete_frames(path, 0) == 3);
    sd_diag_free(&diag);
  }
  free(path);
  free(partial);
  tu_remove_dir(dir);
  free(dir);
}

/* The output file removed under a writer that exchanges names: every flush
 * from then on fails (there is no name to exchange with), and so does the
 * commit of the close. The frame and the close must say so, naming the
 * file, and the process must then shut HDF5 down without crashing: HDF5
 * 1.10 keeps a file whose driver failed to close half torn down and closes
 * it again in H5close (at exit), which crashed on the freed driver. */
static void check_name_removed(void) {
  static const char *fields[] = {"temperature"};
  char *dir = tu_scratch_dir("output_removed");
  char *path = tu_path(dir, "run.h5"), *partial = tu_path(dir, "run.h5.partial"), names[512];
  char why[300];
  if (sd_twin_choose_mode(path, why, sizeof why) != SD_TWIN_EXCHANGE) {
    printf("removed output: skipped, names cannot be exchanged here (%s)\n", why);
  } else {
    pid_t pid = fork();
    CHECK(pid >= 0);
    if (pid == 0) {
      sd_twin_force_mode(SD_TWIN_EXCHANGE);
      sd_diag diag = {0};
      sd_output *o = NULL;
      if (sd_output_open(&o, path, NULL, 0, &diag) != 0)
        _exit(10);
      int rc[4] = {0, 0, 0, 0}; /* frames 0, 1, 2 and the close */
      for (int k = 0; k < 3; k++) {
        sd_particles p;
        if (tu_hot_particles(&p, N_ROWS, (uint64_t)k) != 0)
          _exit(13);
        if (k == 2 && unlink(partial) != 0)
          _exit(14);
        rc[k] = sd_output_frame(o, k * 0.5, k, &p.set, fields, 1, &diag);
        sd_particles_free(&p);
      }
      rc[3] = sd_output_close(o, 1, &diag);
      if (rc[0] || rc[1] || !rc[2] || !rc[3])
        _exit(20);
      if (!diag.text || !strstr(diag.text, "run.h5.partial"))
        _exit(21);
      sd_diag_free(&diag);
      H5close(); /* what exit does */
      _exit(0);
    }
    int status = 0;
    CHECK(waitpid(pid, &status, 0) == pid);
    printf("removed output: the writer %s %d\n",
           WIFEXITED(status) ? "exited with" : "died of signal",
           WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status));
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    list_dir(dir, names, sizeof names);
    printf("removed output: left %s\n", names);
    CHECK(names[0] == '\0'); /* no twin left behind */
  }
  free(path);
  free(partial);
  tu_remove_dir(dir);
  free(dir);
}

int main(void) {
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  static const char *mode_names[3] = {"in place", "exchange", "link"};
  sweep sw[3][2];
  for (int mode = 0; mode < 3; mode++)
    for (int torn = 0; torn < 2; torn++)
      sw[mode][torn] = run_sweep((sd_twin_mode)mode, torn);
  for (int mode = 0; mode < 3; mode++)
    for (int torn = 0; torn < 2; torn++) {
      const sweep *w = &sw[mode][torn];
      printf("%-8s %s kills: %3d kill points (%ld events), %d damaged files, %d with the sixth "
             "frame\n",
             mode_names[mode], torn ? "torn " : "clean", w->points, w->events, w->unreadable,
             w->with_sixth);
      if (mode == SD_TWIN_IN_PLACE)
        continue;
      CHECK(w->points > 0 && w->unreadable == 0);
      /* The armed frame is either wholly there or wholly absent, and both happen. */
      CHECK(w->with_sixth > 0 && w->with_sixth < w->points);
    }
  for (int mode = SD_TWIN_EXCHANGE; mode <= SD_TWIN_LINK; mode++) {
    fail_sweep f = run_fail_sweep((sd_twin_mode)mode);
    printf("%-8s failed events: %3d points, the frame failed at %d, the close at %d, %d damaged "
           "files, %d with the sixth frame\n",
           mode_names[mode], f.points, f.frame_failed, f.close_failed, f.damaged, f.with_sixth);
    CHECK(f.points > 0 && f.damaged == 0 && f.frame_failed > 0);
  }
  /* The negative control: in place, some kill point damages the file. */
  CHECK(sw[0][0].unreadable + sw[0][1].unreadable > 0);
  sd_twin_force_mode(-1);
  check_leftovers();
  check_name_removed();
  return sd_test_finish("unit_output_kill_points");
}
