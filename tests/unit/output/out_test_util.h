/* Helpers shared by the output and checkpoint tests: scratch directories,
 * deterministic field contents, bitwise comparison, HDF5 id accounting. */
#ifndef OUT_TEST_UTIL_H
#define OUT_TEST_UTIL_H

#include "output.h"
#include "particles.h"
#include <hdf5.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static inline uint64_t tu_mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

/* Value of row i of component c of field k for a given seed: arbitrary bits
 * (so a lossy conversion anywhere shows), with a few special doubles. */
static inline void tu_fill_field(sd_field *f, size_t n, uint64_t seed, size_t k) {
  for (int c = 0; c < f->components; c++)
    for (size_t i = 0; i < n; i++) {
      uint64_t r = tu_mix(seed * 1000003u + k * 7919u + (uint64_t)c * 104729u + i);
      switch (f->type) {
      case SLSDEM_FIELD_REAL: {
        double v;
        switch (i % 7) {
        case 0:
          v = -0.0;
          break;
        case 1:
          v = 4.9406564584124654e-324; /* smallest subnormal */
          break;
        case 2:
          v = 1.7976931348623157e308;
          break;
        default: /* a finite double with random mantissa and modest exponent */
          v = ((double)(r >> 11) / 9007199254740992.0 - 0.5) * 1e-3 * (double)(1 + (r & 1023));
        }
        ((double *)f->data[c])[i] = v;
      } break;
      case SLSDEM_FIELD_INT32:
        ((int32_t *)f->data[c])[i] = (int32_t)(uint32_t)r;
        break;
      case SLSDEM_FIELD_INT64:
        ((int64_t *)f->data[c])[i] = (int64_t)r;
        break;
      }
    }
}

/* 1 when component c of f holds exactly the bytes at want (n rows). */
static inline int tu_same(const sd_field *f, int c, const void *want, size_t n) {
  return n == 0 || memcmp(f->data[c], want, n * sd_field_type_size(f->type)) == 0;
}

/* The crash tests' frames: particles with a temperature field, n rows, every
 * field filled from seed. 0, or -1 when the set cannot be built. */
static inline int tu_hot_particles(sd_particles *p, size_t n, uint64_t seed) {
  char why[256];
  if (sd_particles_init(p) != 0)
    return -1;
  if (!sd_field_set_register(&p->set, "temperature", SLSDEM_FIELD_REAL, 1, "K", SLSDEM_FIELD_OUTPUT,
                             443.0, "core", why, sizeof why) ||
      sd_particles_append(p, n, NULL) != 0) {
    sd_particles_free(p);
    return -1;
  }
  for (size_t k = 0; k < p->set.n_fields; k++)
    tu_fill_field(&p->set.fields[k], n, seed, k);
  return 0;
}

/* 1 when /frames/%06d (frame k) of the open file f holds id, position,
 * radius and temperature exactly as tu_hot_particles(n rows, seed k) makes
 * them; 0 when a dataset is missing, unreadable or different. */
static inline int tu_hot_frame_matches(hid_t f, int k, size_t n) {
  sd_particles p;
  if (tu_hot_particles(&p, n, (uint64_t)k) != 0)
    return 0;
  static const char *names[] = {"id", "position", "radius", "temperature"};
  int ok = 1;
  void *buf = malloc(n * 8 + 8);
  for (int a = 0; ok && a < 4; a++) {
    const sd_field *fl = sd_particles_field(&p, names[a]);
    for (int c = 0; ok && c < fl->components; c++) {
      char comp[64], ds_path[128];
      sd_output_component_name(comp, sizeof comp, names[a], fl->components, c);
      snprintf(ds_path, sizeof ds_path, "/frames/%06d/%s", k, comp);
      hid_t ds = H5Dopen2(f, ds_path, H5P_DEFAULT);
      hid_t mt = fl->type == SLSDEM_FIELD_REAL ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
      ok = buf && ds >= 0 && H5Dread(ds, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0 &&
           tu_same(fl, c, buf, n);
      if (ds >= 0)
        H5Dclose(ds);
    }
  }
  free(buf);
  sd_particles_free(&p);
  return ok;
}

/* Forks a child that talks to its parent through a pipe. In the child:
 * returns 0 with *to_parent the pipe's writing end. In the parent: returns
 * the child's pid (or -1) with *from_child the reading end. Each side's other
 * end is closed. stdio is flushed first, so nothing buffered is written twice. */
static inline pid_t tu_fork_piped(int *from_child, int *to_parent) {
  int fds[2];
  *from_child = *to_parent = -1;
  if (pipe(fds) != 0)
    return -1;
  fflush(NULL);
  pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    *to_parent = fds[1];
  } else {
    close(fds[1]);
    *from_child = fds[0];
  }
  return pid;
}

static inline int tu_exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* A fresh scratch directory in the current directory (the test's build dir). */
static inline char *tu_scratch_dir(const char *prefix) {
  char *t = malloc(strlen(prefix) + 16);
  sprintf(t, "./%s.XXXXXX", prefix);
  if (!mkdtemp(t)) {
    perror("mkdtemp");
    exit(2);
  }
  return t;
}

static inline void tu_remove_dir(const char *dir) {
  char cmd[1200];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0)
    fprintf(stderr, "warning: could not remove %s\n", dir);
}

static inline char *tu_path(const char *dir, const char *name) {
  char *p = malloc(strlen(dir) + strlen(name) + 2);
  sprintf(p, "%s/%s", dir, name);
  return p;
}

/* Open HDF5 objects of every kind H5Fget_obj_count sees, over all files.
 * (Dataspaces and property lists are not counted by any public HDF5 call.) */
typedef struct tu_h5_ids {
  ssize_t n[5];
} tu_h5_ids;

static inline tu_h5_ids tu_h5_count(void) {
  static const unsigned kinds[5] = {H5F_OBJ_FILE, H5F_OBJ_GROUP, H5F_OBJ_DATATYPE, H5F_OBJ_DATASET,
                                    H5F_OBJ_ATTR};
  tu_h5_ids c;
  for (int k = 0; k < 5; k++)
    c.n[k] = H5Fget_obj_count((hid_t)H5F_OBJ_ALL, kinds[k]);
  return c;
}

static inline int tu_h5_same(tu_h5_ids a, tu_h5_ids b) {
  static const char *names[5] = {"files", "groups", "datatypes", "datasets", "attributes"};
  int same = 1;
  for (int k = 0; k < 5; k++)
    if (a.n[k] != b.n[k] || a.n[k] < 0) {
      fprintf(stderr, "HDF5 %s open: %lld before, %lld after\n", names[k], (long long)a.n[k],
              (long long)b.n[k]);
      same = 0;
    }
  return same;
}

#endif
