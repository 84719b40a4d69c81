/* What each CPU of this machine gives alone, and what a cache line costs
 * between two CPUs: the facts needed to read the thread figures of the other
 * benchmarks. A pass whose rows stay in one core's caches scales with the
 * cores; rows or pair partners that change hands between threads pay the
 * line's trip between the cores, and a CPU slower at reaching memory than the
 * others holds every step's barrier back.
 *
 * Usage: bench_machine [repeats [cpus|pairs]]  (default 5 repeats, both
 * tables; medians are printed)
 *
 * Per CPU (the thread pinned to it):
 *   - muladd: ns per multiply-add of 32 independent chains (compute bound);
 *   - chase 1 MB / 8 MB / 64 MB: ns per load of a random cyclic walk over the
 *     cache lines of a buffer of that size (latency bound: L2, L3, memory);
 *   - stream: GB/s of a sum over a 64 MB buffer (bandwidth bound).
 * Per pair of CPUs: ns for a cache line to go to the other CPU and back
 * (two threads pinned apart hand a counter to each other). */
#define _GNU_SOURCE
#include "../common/bench_median.h"
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

/* xorshift64*: the walk's order only needs to defeat the prefetchers */
static uint64_t next_random(uint64_t *s) {
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  return *s * 2685821657736338717ull;
}

enum { LINE = 64, CHAINS = 32 };

static double muladd_ns(void) {
  double x[CHAINS];
  for (int k = 0; k < CHAINS; k++)
    x[k] = 1.0 + 1e-3 * k;
  const long n = 20000000;
  double t0 = now();
  for (long i = 0; i < n; i++)
    for (int k = 0; k < CHAINS; k++)
      x[k] = x[k] * 0.9999999 + 1e-9;
  double t = now() - t0;
  double s = 0.0;
  for (int k = 0; k < CHAINS; k++)
    s += x[k];
  if (s == 42.0) /* keeps the chains alive */
    puts("");
  return t / ((double)n * CHAINS) * 1e9;
}

/* a random cycle through the lines of a buffer of bytes bytes: ns per load */
static double chase_ns(size_t bytes) {
  size_t n = bytes / LINE;
  char *buf = aligned_alloc(LINE, n * LINE);
  size_t *order = malloc(n * sizeof *order);
  if (!buf || !order) {
    free(buf);
    free(order);
    return -1.0;
  }
  for (size_t i = 0; i < n; i++)
    order[i] = i;
  uint64_t s = 88172645463325252ull;
  for (size_t i = n - 1; i > 0; i--) {
    size_t j = (size_t)(next_random(&s) % (i + 1));
    size_t t = order[i];
    order[i] = order[j];
    order[j] = t;
  }
  for (size_t i = 0; i < n; i++)
    *(void **)(buf + order[i] * LINE) = buf + order[(i + 1) % n] * LINE;
  free(order);
  void *p = buf;
  for (size_t i = 0; i < n; i++) /* one lap to warm the caches and pages */
    p = *(void **)p;
  const size_t loads = 20000000;
  double t0 = now();
  for (size_t i = 0; i < loads; i++)
    p = *(void **)p;
  double t = now() - t0;
  if (p == NULL)
    puts("");
  free(buf);
  return t / (double)loads * 1e9;
}

static double stream_gbs(void) {
  size_t n = ((size_t)64 << 20) / sizeof(double);
  double *a = malloc(n * sizeof *a);
  if (!a)
    return -1.0;
  for (size_t i = 0; i < n; i++)
    a[i] = (double)i;
  double best = 0.0, s = 0.0;
  for (int r = 0; r < 4; r++) {
    double t0 = now();
    for (size_t i = 0; i < n; i++)
      s += a[i];
    double gbs = (double)(n * sizeof *a) / (now() - t0) / 1e9;
    best = gbs > best ? gbs : best;
  }
  if (s == 42.0)
    puts("");
  free(a);
  return best;
}

typedef struct {
  int cpu;
  long rounds;
  _Atomic long *flag;
  int ok;
} pong_arg;

static void *pong(void *p) {
  pong_arg *a = p;
  a->ok = pin(a->cpu) == 0;
  for (long i = 0; i < a->rounds; i++) {
    while (atomic_load_explicit(a->flag, memory_order_acquire) != 2 * i + 1)
      ;
    atomic_store_explicit(a->flag, 2 * i + 2, memory_order_release);
  }
  return NULL;
}

/* ns for the counter's line to go from cpu a to cpu b and back */
static double round_trip_ns(int a, int b) {
  static _Alignas(LINE) _Atomic long flag;
  atomic_store(&flag, 0);
  pong_arg arg = {b, 1000000, &flag, 0};
  pthread_t other;
  if (pin(a) != 0 || pthread_create(&other, NULL, pong, &arg) != 0)
    return -1.0;
  double t0 = now();
  for (long i = 0; i < arg.rounds; i++) {
    atomic_store_explicit(&flag, 2 * i + 1, memory_order_release);
    while (atomic_load_explicit(&flag, memory_order_acquire) != 2 * i + 2)
      ;
  }
  double t = now() - t0;
  pthread_join(other, NULL);
  return arg.ok ? t / (double)arg.rounds * 1e9 : -1.0;
}

int main(int argc, char **argv) {
  int repeats = argc > 1 ? atoi(argv[1]) : 5;
  if (repeats < 1 || repeats > 99) {
    fprintf(stderr, "bench_machine: repeats must be 1 to 99 (got '%s')\n", argv[1]);
    return 2;
  }
  const char *only = argc > 2 ? argv[2] : "";
  if (*only && strcmp(only, "cpus") != 0 && strcmp(only, "pairs") != 0) {
    fprintf(stderr, "bench_machine: the second argument is 'cpus' or 'pairs' (got '%s')\n", only);
    return 2;
  }
  long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  if (ncpu < 1)
    ncpu = 1;
  if (ncpu > 64)
    ncpu = 64; /* the table stays readable; the pairs grow as ncpu^2 */
  printf("# bench_machine: %ld CPUs, medians of %d\n", ncpu, repeats);
  double v[5][99];
  for (int c = 0; c < ncpu && strcmp(only, "pairs") != 0; c++) {
    if (c == 0)
      printf("%-4s %9s %12s %12s %12s %10s\n", "cpu", "muladd_ns", "chase1MB_ns", "chase8MB_ns",
             "chase64MB_ns", "stream_GBs");
    if (pin(c) != 0) {
      printf("%-4d (cannot pin to this CPU)\n", c);
      continue;
    }
    for (int r = 0; r < repeats; r++) {
      v[0][r] = muladd_ns();
      v[1][r] = chase_ns((size_t)1 << 20);
      v[2][r] = chase_ns((size_t)8 << 20);
      v[3][r] = chase_ns((size_t)64 << 20);
      v[4][r] = stream_gbs();
    }
    printf("%-4d %9.3f %12.2f %12.2f %12.2f %10.2f\n", c, bench_median(v[0], repeats),
           bench_median(v[1], repeats), bench_median(v[2], repeats), bench_median(v[3], repeats),
           bench_median(v[4], repeats));
  }
  if (strcmp(only, "cpus") == 0)
    return 0;
  printf("%-9s %14s\n", "cpus", "round_trip_ns");
  for (int a = 0; a < ncpu; a++)
    for (int b = a + 1; b < ncpu; b++) {
      for (int r = 0; r < repeats; r++)
        v[0][r] = round_trip_ns(a, b);
      printf("%d-%-7d %14.1f\n", a, b, bench_median(v[0], repeats));
    }
  return 0;
}
