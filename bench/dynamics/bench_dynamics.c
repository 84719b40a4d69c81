/* dynamics.dem kernel benchmarks. Usage:
 *   bench_dynamics throughput [steps] [1|all] [simd]
 *                                       particle-steps/s, 1 thread and all threads, bytes per
 *                                       particle: 16000 and 64000 PA12 spheres of 50 um in a
 *                                       resting simple-cubic bed (6 contacts each, gravity,
 *                                       friction 0.5), median of 5 runs ("1": one thread only;
 *                                       simd: auto, baseline, avx2 or avx512, as the module's
 *                                       parameter, auto by default)
 *   bench_dynamics packing [n] [R]      pour and settle n (5000) spheres, mu = 0 and 0.5:
 *                                       bulk packing fraction (the 5000 case of the test);
 *                                       R >= 2: multi-rate steps of R sub-steps
 *   bench_dynamics freeze [n]           the same pour with and without freezing of the deep
 *                                       bed: wall time and packing fraction
 *   bench_dynamics free [steps]         free flight: a falling cloud landing on a floor and a
 *                                       granular gas (16250 grains each, friction 0.5), with
 *                                       it off, marks until the rebuild only, and with
 *                                       coast_reach 0.25 (the module default is 0): particle-
 *                                       steps per CPU-second and the share in free flight,
 *                                       median of 3, one thread
 * bench/dynamics/lammps_compare.sh runs the throughput bed in LAMMPS. */
#include "../../tests/validation/dynamics_common/pour.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* CPU seconds of the process: on a shared machine the wall clock also counts
 * the time other jobs held the core; CPU time does not (cache sharing remains). */
static double cpu_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static size_t field_bytes(const sd_field_set *set) {
  size_t b = 0;
  for (size_t k = 0; k < set->n_fields; k++)
    b += (size_t)set->fields[k].components * sd_field_type_size(set->fields[k].type);
  return b;
}

/* nx x nx x nz spheres on a simple cubic lattice of spacing 0.999 d resting on
 * a floor (periodic in x, y). */
static void lattice_bed(dem_world *w, int nx, int nz, double friction) {
  const double r = 25e-6, a = 0.999 * 2 * r;
  double lo[3] = {0, 0, 0}, hi[3] = {nx * a, nx * a, (nz + 4) * a};
  slsdem_boundary b[3] = {SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_WALL};
  world_init(w, lo, hi, b, -9.81, SD_DEM_HERTZ, friction > 0, 0, 0);
  w->report_moves = 1; /* the neighbour check as in slsdem run */
  w->mat[0].friction = friction;
  world_prepare(w);
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < nx; j++)
      for (int i = 0; i < nx; i++)
        world_add(w, (i + 0.5) * a, (j + 0.5) * a, r * 0.999 + k * a, r, 0);
}

static void throughput(long steps, int only_one, int simd) {
  int threads_all = 1;
#ifdef _OPENMP
  threads_all = omp_get_max_threads();
#endif
  if (only_one)
    threads_all = 1;
  static const char *simd_names[] = {"auto", "baseline", "avx2", "avx512"};
  printf("dynamics.dem kernel, PA12 d = 50 um, Hertz-Tsuji e = 0.5, friction 0.5, resting "
         "simple-cubic bed, dt = 0.01 t_c(1 m/s); %ld steps, median of 5, simd %s\n",
         steps, simd_names[simd]);
  printf("%9s %8s | %14s %14s %14s | %10s %10s %10s\n", "particles", "threads", "p-steps/s",
         "per thread", "per CPU-s", "B/particle", "pairs/p", "builds");
  const int shapes[2][2] = {{20, 40}, {40, 40}};
  for (int s = 0; s < 2; s++) {
    for (int tc = 0; tc < 2; tc++) {
      int threads = tc == 0 ? 1 : threads_all;
      if (tc == 1 && threads_all == 1)
        continue;
      double t[5], tc_cpu[5];
      size_t n = 0, bytes = 0;
      double pairs_per = 0;
      long long builds = 0;
      for (int rep = 0; rep < 5; rep++) {
        dem_world w;
        lattice_bed(&w, shapes[s][0], shapes[s][1], 0.5);
        w.model.threads = threads;
        w.model.simd = simd;
        w.continuous = 1; /* as the module's sub-steps: nothing else writes between steps */
        sd_dem_arrays a;
        world_arrays(&w, &a);
        double dt = sd_dem_stable_dt(&w.model, &a, 1.0, 0.01, 0.2);
        if (rep == 0 && tc == 0)
          printf("(%zu particles: dt = %.4e s)\n", a.n, dt);
        sd_dem_report rep_out;
        /* the first build and as many steps as are timed outside the timing, as
         * lammps_compare.sh does for LAMMPS */
        for (long k = 0; k <= steps; k++)
          world_step(&w, dt, 0, &rep_out);
        double t0 = now(), c0 = cpu_now();
        for (long k = 0; k < steps; k++)
          world_step(&w, dt, 0, &rep_out);
        t[rep] = now() - t0;
        tc_cpu[rep] = cpu_now() - c0;
        n = w.p.set.n;
        /* fields, pair list and pair fields, the kernel's scratch rows (packed
         * particle rows and force accumulators; when threaded, the threads'
         * pair lists and shared springs, or per-pair slots), the neighbour
         * list's reference positions, radius, id */
        bytes = field_bytes(&w.p.set) +
                (field_bytes(&w.pairs.set) + sizeof(slsdem_pair) + 2 * sizeof(int64_t)) *
                    w.pairs.set.n / n +
                (w.scratch.cap_pairs * 9 * sizeof(double) +
                 w.scratch.owned.cap_entries * sizeof(uint64_t) +
                 w.scratch.owned.cap_defer * (sizeof(size_t) + 3 * sizeof(double))) /
                    n +
                w.scratch.cap_particles * SD_DEM_ROW_DOUBLES * sizeof(double) / n +
                w.scratch.cap_fk * SD_DEM_FORCE_DOUBLES * sizeof(double) / n + 5 * sizeof(double) +
                sizeof(int64_t);
        pairs_per = (double)w.pairs.set.n / (double)n;
        builds = (long long)w.nb.builds;
        world_free(&w);
      }
      qsort(t, 5, sizeof *t, cmp);
      qsort(tc_cpu, 5, sizeof *tc_cpu, cmp);
      double ps = (double)n * (double)steps / t[2];
      double pc = (double)n * (double)steps / tc_cpu[2];
      printf("%9zu %8d | %14.3e %14.3e %14.3e | %10zu %10.2f %10lld\n", n, threads, ps,
             ps / threads, pc, bytes, pairs_per, builds);
    }
  }
}

static void packing(size_t n, int rates) {
  printf("pour and settle %zu spheres (d = 1 mm, E = 2 MPa, e = 0.1, periodic column of "
         "%.0f d)%s: bulk packing fraction\n",
         n, sqrt((double)n / 1000.0) * 8.0, rates >= 2 ? ", multi-rate steps" : "");
  for (int f = 0; f < 2; f++) {
    pour_setup s;
    pour_result r;
    pour_defaults(&s);
    s.n = n;
    s.lateral = sqrt((double)n / 1000.0) * 8.0; /* same bed height as the test */
    s.friction = f ? 0.5 : 0.0;
    s.dt_fraction = f ? 0.02 : 0.05;
    s.rates = rates;
    if (pour_and_settle(&s, &r) != 0) {
      printf("failed\n");
      continue;
    }
    printf("mu = %.1f: phi_bulk = %.4f over %zu bulk particles, settled %d at t = %.3f s, "
           "%ld steps, %.1f s wall\n",
           s.friction, r.phi_bulk, r.n_bulk, r.settled, r.time, r.steps, r.wall_seconds);
  }
}

static void freeze(size_t n) {
  printf("freezing the deep bed (depth 4 d, speed < 1 mm/s), %zu spheres, mu = 0.5\n", n);
  for (int f = 0; f < 2; f++) {
    pour_setup s;
    pour_result r;
    pour_defaults(&s);
    s.n = n;
    s.lateral = sqrt((double)n / 1000.0) * 8.0;
    s.friction = 0.5;
    s.freeze_depth = f ? 4.0 : 0.0;
    if (pour_and_settle(&s, &r) != 0) {
      printf("failed\n");
      continue;
    }
    printf("freeze %-3s: phi_bulk = %.4f, settled %d at t = %.3f s, %ld steps, %.1f s wall, "
           "%zu frozen at the end\n",
           f ? "on" : "off", r.phi_bulk, r.settled, r.time, r.steps, r.wall_seconds, r.frozen);
  }
}

static void free_flight(long steps) {
  printf("free flight: 25 x 25 x 26 grains of 50 um on a jittered lattice (spacing 1.3 d), "
         "Hertz-Tsuji e = 0.5, friction 0.5, dt = 0.02 t_c(1 m/s), %ld steps, one thread, "
         "median of 3\n",
         steps);
  printf("%-5s %-22s | %14s %10s %10s\n", "scene", "free flight", "p-steps/CPU-s", "in flight",
         "contacts");
  const char *scenes[] = {"pour", "gas"};
  for (int scene = 0; scene < 2; scene++)
    for (int mode = 0; mode < 3; mode++) {
      double tc[3], share = 0.0;
      long long contacts = 0;
      size_t n = 0;
      for (int rep = 0; rep < 3; rep++) {
        const double r = 25e-6;
        double lo[3], hi[3];
        cloud_box(25, 26, r, lo, hi);
        slsdem_boundary b[3] = {SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC,
                                SLSDEM_BOUNDARY_WALL};
        dem_world w;
        world_init(&w, lo, hi, b, -9.81, SD_DEM_HERTZ, 1, 0, 0);
        w.mat[0].friction = 0.5;
        world_prepare(&w);
        w.model.threads = 1;
        w.continuous = 1;
        w.coast = mode > 0;
        w.report_moves = 1;
        cloud_fill(&w, 25, 26, r, scene);
        w.coast_reach = mode == 2 ? 0.25 * w.nb.skin : 0.0;
        sd_dem_arrays a;
        world_arrays(&w, &a);
        double dt = sd_dem_stable_dt(&w.model, &a, 1.0, 0.02, 0.2);
        sd_dem_report rep_out;
        world_step(&w, dt, 0, &rep_out);
        long long c0s = w.coasting_steps;
        double c0 = cpu_now();
        for (long k = 0; k < steps; k++)
          world_step(&w, dt, 0, &rep_out);
        tc[rep] = cpu_now() - c0;
        n = w.p.set.n;
        share = (double)(w.coasting_steps - c0s) / ((double)n * (double)steps);
        contacts = rep_out.contacts;
        world_free(&w);
      }
      qsort(tc, 3, sizeof *tc, cmp);
      const char *names[] = {"off", "until the rebuild", "coast_reach 0.25"};
      printf("%-5s %-22s | %14.3e %9.1f%% %10lld\n", scenes[scene], names[mode],
             (double)n * (double)steps / tc[1], 100.0 * share, contacts);
    }
}

int main(int argc, char **argv) {
  const char *mode = argc > 1 ? argv[1] : "throughput";
  if (!strcmp(mode, "throughput")) {
    const char *simd_name = argc > 4 ? argv[4] : "auto";
    const int simd = !strcmp(simd_name, "baseline") ? SD_DEM_SIMD_BASELINE
                     : !strcmp(simd_name, "avx2")   ? SD_DEM_SIMD_AVX2
                     : !strcmp(simd_name, "avx512") ? SD_DEM_SIMD_AVX512
                     : !strcmp(simd_name, "auto")   ? SD_DEM_SIMD_AUTO
                                                    : -1;
    if (simd < 0 || !sd_dem_simd_supported(simd)) {
      fprintf(stderr,
              "bench_dynamics throughput: simd '%s' is not one of auto, baseline, avx2, avx512 "
              "that this CPU and build have\n",
              simd_name);
      return 2;
    }
    throughput(argc > 2 ? atol(argv[2]) : 1000, argc > 3 && !strcmp(argv[3], "1"), simd);
  } else if (!strcmp(mode, "packing"))
    packing(argc > 2 ? (size_t)atol(argv[2]) : 5000, argc > 3 ? atoi(argv[3]) : 1);
  else if (!strcmp(mode, "free"))
    free_flight(argc > 2 ? atol(argv[2]) : 2000);
  else if (!strcmp(mode, "freeze"))
    freeze(argc > 2 ? (size_t)atol(argv[2]) : 5000);
  else {
    fprintf(stderr, "usage: bench_dynamics throughput [steps] [1|all] [simd] | packing [n] [R] | "
                    "freeze [n] | free [steps]\n");
    return 2;
  }
  return 0;
}
