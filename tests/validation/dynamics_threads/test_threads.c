/* The contact loop gives the same bits with one thread and with two: each
 * thread computes the pairs of its own rows in list order and adds only into
 * them (sd_dem_owned: a pair shared by two threads is computed by both, its
 * spring written after a barrier), or, without a pairs_version (and for the
 * linear law), computes each pair into its own slot and sums the slots of its
 * own rows in list order, as the one-thread loop sums them; the finishing
 * pass adds the report's sums by fixed chunks of rows. And the same bits whether
 * a step prepares its own particle rows or reuses those the last step
 * prepared at its end (sd_dem_arrays.continues). A disordered, colliding
 * bed of 9216 grains (above the sizes at which the loops are threaded), with
 * friction, tangential history and rotation, run 300 steps both ways. */
#include "../dynamics_common/dem_harness.h"
#include "sd_test.h"
#include <math.h>
#include <string.h>

/* The split of the owned rows at the end of a run (threads owning rows). */
typedef struct split_seen {
  int owned, from_prior;
  size_t ghosts;                  /* rows one thread reads of the other's */
  unsigned long long ghost_steps; /* steps that read them from their packed copies */
  double share_cost[2], block_cost_max, balance_seconds, finish_balance_seconds;
} split_seen;

static void run(int threads, int continuous, int law, int slots, size_t *n_out, double **state,
                sd_dem_report *last, split_seen *split) {
  dem_world w;
  colliding_bed(&w, 24, 16, 25e-6, (sd_dem_law)law, 1, 7);
  w.model.threads = threads;
  w.model.ghosts = 1; /* the shared partners from their copies (the module's ghosts: true) */
  w.continuous = continuous;
  w.no_pairs_version = slots;
  size_t n = w.p.set.n;
  sd_dem_arrays arr;
  world_arrays(&w, &arr);
  double dt = sd_dem_stable_dt(&w.model, &arr, 1.0, 0.01, 0.2);
  sd_dem_report rep;
  for (int s = 0; s < 300; s++)
    if (world_step(&w, dt, 0, &rep) != 0)
      break;
  const char *names[] = {"position", "velocity", "angular_velocity", "force"};
  *state = malloc(12 * n * sizeof **state);
  for (int f = 0; f < 4; f++)
    for (int c = 0; c < 3; c++)
      memcpy(*state + (size_t)(3 * f + c) * n, world_real(&w, names[f], c), n * sizeof(double));
  *n_out = n;
  *last = rep;
  const sd_dem_owned *o = &w.scratch.owned;
  memset(split, 0, sizeof *split);
  split->owned = o->version != 0 && o->threads == 2;
  if (split->owned) {
    split->from_prior = o->from_prior;
    split->ghosts = o->n_ghosts;
    split->ghost_steps = (unsigned long long)o->ghost_steps;
    split->share_cost[0] = o->share_cost[0];
    split->share_cost[1] = o->share_cost[1];
    split->block_cost_max = o->block_cost_max;
    split->balance_seconds = o->pair_seconds_slowest / o->pair_seconds_mean;
    split->finish_balance_seconds = o->finish_seconds_slowest / o->finish_seconds_mean;
  }
  printf("law %d, %d thread(s)%s, rows %s: %zu grains, %zu pairs listed, %lld contacts at the "
         "end\n",
         law, threads, slots ? " with per-pair slots" : "",
         continuous ? "reused" : "prepared each step", n, w.pairs.set.n, rep.contacts);
  world_free(&w);
}

static int count_differences(const double *a, const double *b, size_t n) {
  size_t differ = 0;
  for (size_t k = 0; k < n; k++)
    differ += memcmp(&a[k], &b[k], sizeof(double)) != 0;
  return (int)differ;
}

int main(void) {
  for (int law = 0; law < 2; law++) {
    size_t n1, n2, n3, n4, n5;
    double *s1, *s2, *s3, *s4, *s5;
    sd_dem_report r1, r2, r3, r4, r5;
    split_seen p1, p2, p3, p4, p5;
    run(1, 0, law, 0, &n1, &s1, &r1, &p1);
    run(2, 0, law, 0, &n2, &s2, &r2, &p2);
    run(1, 1, law, 0, &n3, &s3, &r3, &p3);
    run(2, 0, law, 1, &n4, &s4, &r4, &p4);
    run(2, 1, law, 0, &n5, &s5, &r5, &p5);
    /* two threads that reuse the rows take the partners they share from the
     * ghosts their owner packed (sd_dem_owned), in all but the steps after a
     * new split or list; rows prepared anew never do */
    CHECK(p5.owned == (law == SD_DEM_HERTZ));
    if (p5.owned) {
      printf("law %d: %zu ghost rows, read from their copies in %llu of 300 steps\n", law,
             p5.ghosts, p5.ghost_steps);
      CHECK(p5.ghosts > 0 && p5.ghost_steps > 150);
      CHECK(p2.ghost_steps == 0);
    }
    /* the owned rows (Hertz, with a pairs_version): the ranges split from the
     * pair times measured since the last split, not from the first guess
     * (pair counts), and apart by at most one block's cost (the split is
     * contiguous in blocks) */
    CHECK(!p1.owned && !p3.owned && !p4.owned);
    CHECK(p2.owned == (law == SD_DEM_HERTZ));
    if (p2.owned) {
      double gap = fabs(p2.share_cost[0] - p2.share_cost[1]);
      printf("law %d: owned ranges of pair cost %.6g and %.6g (largest block %.6g), pair time "
             "slowest over mean %.3f, the pass after them %.3f\n",
             law, p2.share_cost[0], p2.share_cost[1], p2.block_cost_max, p2.balance_seconds,
             p2.finish_balance_seconds);
      CHECK(!p2.from_prior);
      CHECK(p2.share_cost[0] > 0.0 && p2.share_cost[1] > 0.0);
      CHECK(gap <= p2.block_cost_max);
      CHECK(p2.balance_seconds >= 1.0 && isfinite(p2.balance_seconds));
      CHECK(p2.finish_balance_seconds >= 1.0 && isfinite(p2.finish_balance_seconds));
    }
    CHECK(n1 == n2 && n1 == n3 && n1 == n4 && n1 == n5);
    int d12 = count_differences(s1, s2, 12 * n1), d13 = count_differences(s1, s3, 12 * n1),
        d14 = count_differences(s1, s4, 12 * n1), d15 = count_differences(s1, s5, 12 * n1);
    printf("law %d: %d of %zu state values differ between 1 and 2 threads, %d between prepared "
           "and reused rows, %d between 1 thread and 2 with per-pair slots, %d between 1 thread "
           "and 2 reusing the rows (ghosts)\n",
           law, d12, 12 * n1, d13, d14, d15);
    CHECK(d12 == 0);
    CHECK(d13 == 0);
    CHECK(d14 == 0);
    CHECK(d15 == 0);
    /* a pair two threads share counts once */
    CHECK(r1.contacts > 0 && r1.contacts == r2.contacts && r1.contacts == r4.contacts &&
          r1.contacts == r5.contacts);
    /* the report's sums too: the finishing pass adds its chunks of rows in
     * chunk order, whatever the thread count */
    const double q1[] = {r1.kinetic,       r1.force_ratio,     r1.max_speed,
                         r1.contact_speed, r1.max_overlap_rel, r1.approach_time};
    const double q2[] = {r2.kinetic,       r2.force_ratio,     r2.max_speed,
                         r2.contact_speed, r2.max_overlap_rel, r2.approach_time};
    const double q3[] = {r3.kinetic,       r3.force_ratio,     r3.max_speed,
                         r3.contact_speed, r3.max_overlap_rel, r3.approach_time};
    const double q4[] = {r4.kinetic,       r4.force_ratio,     r4.max_speed,
                         r4.contact_speed, r4.max_overlap_rel, r4.approach_time};
    const double q5[] = {r5.kinetic,       r5.force_ratio,     r5.max_speed,
                         r5.contact_speed, r5.max_overlap_rel, r5.approach_time};
    int e12 = count_differences(q1, q2, 6), e13 = count_differences(q1, q3, 6),
        e14 = count_differences(q1, q4, 6), e15 = count_differences(q1, q5, 6);
    printf("law %d: kinetic energy %.17g J, force ratio %.17g; %d of 6 report values differ "
           "between 1 and 2 threads, %d between prepared and reused rows\n",
           law, r1.kinetic, r1.force_ratio, e12, e13);
    CHECK(r1.kinetic > 0.0 && r1.force_ratio > 0.0);
    CHECK(e12 == 0);
    CHECK(e13 == 0);
    CHECK(e14 == 0);
    CHECK(e15 == 0);
    free(s5);
    free(s1);
    free(s2);
    free(s3);
    free(s4);
  }
  return sd_test_finish("validation_dynamics_threads");
}
