/* Output and checkpoint throughput.
 *
 * For 1e4, 1e5 and 1e6 particles with 6 fields (id, position, radius,
 * material, temperature, velocity: 10 datasets, 76 bytes per particle) it
 * prints the median over 5 repeats of: seconds per output frame (HDF5 write,
 * flush, XDMF rewrite) and MB/s; seconds to write a checkpoint (including
 * fsync and rename) and to read it back. Files go to the directory given as
 * the first argument (default: the current directory) and are removed after.
 * Frame writes end in the page cache (H5Fflush does not fsync); checkpoint
 * writes are fsync'd, so they measure the disk.
 *
 * Usage: bench_output [DIR] [--max N] [--no-xdmf]
 */
#include "checkpoint.h"
#include "output.h"

#include "../common/bench_median.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define REPEATS 5

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void die(const char *what, sd_diag *diag) {
  fprintf(stderr, "bench_output: %s\n%s", what, diag->text ? diag->text : "");
  exit(1);
}

static void make_particles(sd_particles *p, size_t n) {
  char why[256];
  unsigned fl = SLSDEM_FIELD_OUTPUT | SLSDEM_FIELD_CHECKPOINT;
  if (sd_particles_init(p) ||
      !sd_field_set_register(&p->set, "temperature", SLSDEM_FIELD_REAL, 1, "K", fl, 443.0, "core",
                             why, sizeof why) ||
      !sd_field_set_register(&p->set, "velocity", SLSDEM_FIELD_REAL, 3, "m/s", fl, 0.0, "core", why,
                             sizeof why) ||
      sd_particles_append(p, n, NULL)) {
    fprintf(stderr, "bench_output: cannot build %zu particles\n", n);
    exit(1);
  }
  for (size_t k = 0; k < p->set.n_fields; k++) {
    sd_field *f = &p->set.fields[k];
    for (int c = 0; c < f->components; c++)
      for (size_t i = 0; i < n; i++) {
        if (f->type == SLSDEM_FIELD_REAL)
          ((double *)f->data[c])[i] = 1e-6 * (double)(i * (k + 1) + (size_t)c);
        else if (f->type == SLSDEM_FIELD_INT32)
          ((int32_t *)f->data[c])[i] = (int32_t)(i % 3);
      }
  }
}

int main(int argc, char **argv) {
  const char *dir = ".";
  size_t max_n = 1000000;
  int xdmf = 1;
  for (int a = 1; a < argc; a++) {
    if (strcmp(argv[a], "--no-xdmf") == 0)
      xdmf = 0;
    else if (strcmp(argv[a], "--max") == 0 && a + 1 < argc)
      max_n = (size_t)strtod(argv[++a], NULL);
    else
      dir = argv[a];
  }
  static const char *fields[] = {"material", "temperature", "velocity"};
  char path[4096], ckpt[4096];
  snprintf(path, sizeof path, "%s/bench_output.h5", dir);
  snprintf(ckpt, sizeof ckpt, "%s/bench_output.ckpt.h5", dir);
  printf("output frames: 6 fields (id, position, radius, material, temperature, velocity), "
         "median of %d, XDMF sidecar %s\n",
         REPEATS, xdmf ? "on" : "off");
  printf("%10s %12s %12s %10s | %12s %10s | %12s %10s\n", "particles", "MB/frame", "s/frame",
         "MB/s", "ckpt write s", "MB/s", "ckpt read s", "MB/s");
  for (size_t n = 10000; n <= max_n; n *= 10) {
    sd_particles p;
    make_particles(&p, n);
    double mb = (double)n * (8 + 3 * 8 + 8 + 4 + 8 + 3 * 8) / 1e6;
    sd_diag diag = {0};
    sd_output *o = NULL;
    if (sd_output_open(&o, path, NULL, xdmf, &diag))
      die("open failed", &diag);
    double tf[REPEATS], tw[REPEATS], tr[REPEATS];
    for (int r = 0; r < REPEATS; r++) {
      double t0 = now();
      if (sd_output_frame(o, r * 1e-3, r, &p.set, fields, 3, &diag))
        die("frame failed", &diag);
      tf[r] = now() - t0;
      if (getenv("BENCH_VERBOSE"))
        fprintf(stderr, "frame %d: %.4f s\n", r, tf[r]);
    }
    if (sd_output_close(o, 1, &diag))
      die("close failed", &diag);
    unlink(path);
    char xdmf[4200];
    snprintf(xdmf, sizeof xdmf, "%s/bench_output.xdmf2", dir);
    unlink(xdmf);
    sd_particles q;
    make_particles(&q, 0);
    for (int r = 0; r < REPEATS; r++) {
      double t0 = now();
      if (sd_checkpoint_write(ckpt, 1.0, r, (int64_t)n, &p.set, NULL, NULL, 0, &diag))
        die("checkpoint write failed", &diag);
      tw[r] = now() - t0;
      double t;
      int64_t s, nid;
      sd_blob *b;
      size_t nb;
      t0 = now();
      if (sd_checkpoint_read(ckpt, &t, &s, &nid, &q.set, NULL, &b, &nb, &diag))
        die("checkpoint read failed", &diag);
      tr[r] = now() - t0;
      sd_blobs_free(b, nb);
    }
    unlink(ckpt);
    double mf = bench_median(tf, REPEATS), mw = bench_median(tw, REPEATS),
           mr = bench_median(tr, REPEATS);
    printf("%10zu %12.2f %12.5f %10.0f | %12.5f %10.0f | %12.5f %10.0f\n", n, mb, mf, mb / mf, mw,
           mb / mw, mr, mb / mr);
    fflush(stdout);
    sd_particles_free(&q);
    sd_particles_free(&p);
    sd_diag_free(&diag);
  }
  return 0;
}
