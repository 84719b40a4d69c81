/* The granular-dynamics kernel of dynamics.dem on plain arrays (no host):
 * contact forces over a pair list, plane walls, gravity, velocity Verlet,
 * freezing of the deep bed. The module and the validation tests both drive
 * it, so the tests exercise exactly the code that runs.
 *
 * Velocity Verlet, written as one call per step so the pair list is only
 * used at positions the caller has validated:
 *   F_n = F(x_n, v~_n)                 v~_n = v_{n-1/2} + dt_prev/2 F_{n-1}/m
 *   v_n = v_{n-1/2} + dt_prev/2 F_n/m  (full step: energies are taken here)
 *   v_{n+1/2} = v_n + dt/2 F_n/m,  x_{n+1} = x_n + dt v_{n+1/2}
 * So between calls the velocity arrays hold v at the half step before the
 * positions' time (leapfrog storage). Without damping v~ is not used and the
 * scheme is exactly velocity Verlet (symplectic); with damping the
 * predictor keeps it second order.
 */
#ifndef SD_DEM_SYSTEM_H
#define SD_DEM_SYSTEM_H

#include <slsdem/host.h>
#include <stddef.h>
#include <stdint.h>

typedef enum sd_dem_law { SD_DEM_HERTZ = 0, SD_DEM_LINEAR = 1 } sd_dem_law;

typedef struct sd_dem_material {
  double density, youngs, poisson, restitution, friction, rolling_friction;
} sd_dem_material;

/* Coefficients of one material pair (or material and wall). */
typedef struct sd_dem_coef {
  double e_star, g_star; /* Pa */
  double alpha;          /* Tsuji damping factor for the pair's restitution */
  double mu, mu_roll;
} sd_dem_coef;

enum { SD_DEM_SIMD_AUTO = 0, SD_DEM_SIMD_BASELINE, SD_DEM_SIMD_AVX2, SD_DEM_SIMD_AVX512 };

/* 1 when this CPU (and this build) runs the contact kernel with simd
 * (SD_DEM_SIMD_*); auto and baseline always run. */
int sd_dem_simd_supported(int simd);

typedef struct sd_dem_model {
  sd_dem_law law;
  int clamp;      /* tensile normal forces set to zero */
  int tangential; /* tangential spring with history and Coulomb friction */
  int rolling;    /* rolling resistance torque */
  int rotation;   /* angular velocities integrated (tangential or rolling) */
  /* threads that own their rows copy the partners they share into ghost
   * slots at the end of each step (sd_dem_owned); the same bits either way */
  int ghosts;
  int threads; /* OpenMP threads for the pair and particle loops (>= 1) */
  double gravity[3];
  double lo[3], hi[3], length[3];
  int periodic[3], wall[3];                   /* neither: open */
  double linear_k, linear_c, linear_kt_ratio; /* linear law */
  /* recoater blade: a thin rigid plate x = blade_x, z >= blade_z (lower
   * edge), moving at blade_v along +x; grains touch it like a wall */
  int blade;
  double blade_x, blade_z, blade_v;
  /* the caller's cap on the growth of the adaptive step from one step to the
   * next (dynamics.dem: 1.2), 0: none. With a cap g, a pair or wall whose gap
   * takes at least (1 + 2 g) dt to close at its closing speed is left out of
   * sd_dem_stats.closing_t and approach_t: the bound it gives,
   * max((t - dt) / 2, ...) (sd_dem_closing_dt), is above g dt and cannot
   * bind. The largest closing speed still counts every pair. */
  double growth_cap;
  /* the vector instructions of the contact kernel (SD_DEM_SIMD_*): auto takes
   * the widest the CPU has; every choice gives the same bits */
  int simd;
  int32_t n_materials;
  sd_dem_material *mat;   /* n_materials */
  sd_dem_coef *coef;      /* n_materials^2, [a * n + b] */
  sd_dem_coef *wall_coef; /* n_materials: rigid walls */
} sd_dem_model;

typedef struct sd_dem_arrays {
  size_t n;
  double *x, *y, *z, *vx, *vy, *vz, *fx, *fy, *fz;
  double *wx, *wy, *wz, *tx, *ty, *tz; /* NULL when model->rotation is 0 */
  const double *r;
  const int32_t *mat;
  int32_t *frozen; /* NULL: nothing frozen */
  size_t n_pairs;
  const slsdem_pair *pairs;
  double *hx, *hy, *hz; /* tangential history per pair, NULL when off */
  /* 1: the caller guarantees that the particles and every field above are as
   * the last sd_dem_step left them (same rows in the same order, nothing
   * written since; the pair list may have been rebuilt). The step then uses
   * the rows the last step prepared for it at its end (bit for bit what it
   * would prepare itself) and skips one pass over the particles. */
  int continues;
  /* 1: the caller does not need sd_dem_report.force_ratio from this step */
  int no_balance;
  /* per row, nonzero: in free flight until the pair list is rebuilt (see
   * sd_dem_mark_coasting, which marks 1), NULL: none. Owned by the caller;
   * the step marks 2 a row whose force m g and zero torque it has stored, and
   * may clear an entry whose row met a wall after all
   * (sd_dem_report.coast_breaks). Mark anew after anything rewrites the
   * force fields (a restore). */
  uint8_t *coast;
  /* a number that changes whenever the pair list is rebuilt (0: unknown).
   * With it, threaded Hertz steps give each thread the pairs of its own rows
   * once per list (sd_dem_owned) instead of per-pair slots. */
  uint64_t pairs_version;
  /* a number that changes whenever the caller sets coast or frozen anew
   * (sd_dem_mark_coasting, sd_dem_update_frozen, a restore; 0: unknown).
   * With it and pairs_version, a one-thread Hertz step reads which pairs to
   * skip from bits it makes once per list and marks, instead of four flags
   * per pair. */
  uint64_t marks_version;
} sd_dem_arrays;

/* Threaded Hertz steps without slots: thread t owns the rows of the owner
 * blocks (128 rows) [bounds[t], bounds[t + 1]) for the life of one pair
 * list, computes every listed pair that touches them, in list order, and
 * adds each result only into its own rows; a pair between two threads' rows
 * is computed by both. So each row gets its terms in the one-thread order
 * and nothing is summed afterwards. The tangential spring of a shared pair
 * is read by both and written, after a barrier, by the owner of its i (from
 * defer_*). The ranges have equal pair time as measured over all the steps
 * since the last split: each range's time per step shared out over its
 * blocks by their counts (pairs read, a skipped pair a quarter), summed over
 * the steps, so that one noisy step cannot skew a split kept for hundreds of
 * steps. With nothing measured yet, the blocks' counts of pair ends stand
 * for their time. A split is made again after PRIOR_STEPS steps (a guess)
 * or RESPLIT_STEPS steps (measured), also within one list. */
typedef struct sd_dem_owned {
  uint64_t version;         /* the pair list these were made for (0: none) */
  size_t n, np, threads;    /* and its rows, pairs, threads */
  size_t *bounds;           /* threads + 1, in owner blocks */
  size_t *start;            /* threads + 1: thread t's entries [start[t], start[t + 1]) */
  uint64_t *entries;        /* 4 q + sides: 1 the pair's i is the thread's, 2 its j */
  slsdem_pair *entry_pairs; /* per entry: its pair's rows (i, j), read in entry order */
  size_t *defer_start;      /* threads + 1: room for the springs thread t defers */
  size_t *defer_n;          /* threads: springs deferred in this step */
  size_t *defer_q;          /* pair of each deferred spring */
  double *defer_h;          /* 3 per deferred spring */
  double *block_pair_cost;  /* per owner block: pair time (s) summed since the last split */
  double *block_step_cost;  /* per owner block: this step's count (pairs read, skips 1/4) */
  double *share_cost;       /* threads: the cost the split gave each range */
  double block_cost_max;    /* the largest block cost the split was made from */
  int from_prior;           /* the split is from pair counts, not from measured costs */
  size_t split_steps;       /* steps made with this split (a list may have several) */
  double *pair_seconds;     /* threads: the last step's pair time of each range (s) */
  /* over all threaded steps: the slowest range's pair time and the mean
   * range's, summed (s): their ratio is the pairs' balance (1: no wait) */
  double pair_seconds_slowest, pair_seconds_mean;
  /* the same for the pass after the pairs (its own ranges, row_bounds) */
  double *finish_seconds; /* threads: the last step's time of each range (s) */
  double finish_seconds_slowest, finish_seconds_mean;
  /* Ghosts: the rows a thread reads as partners but does not own, copied by
   * the thread that finished them at the end of its finishing pass. The
   * reader then takes them from one buffer in slot order, instead of missing
   * on lines last written on the other core, which took 100-470 ns each to
   * cross on a cloud machine (docs/performance-dynamics.md). Used only by a
   * step that continues the last one's rows with the same lists; the copies
   * are exact, so the results are the same bits. */
  size_t n_ghosts;
  size_t *ghost_rows; /* the row of each slot, in row order */
  size_t *entry_slot; /* per entry: its partner's slot (sides 1 and 2; unused for 3) */
  double *ghost;      /* SD_DEM_GHOST_DOUBLES per slot: the packed row, velocity, spin */
  uint64_t made;      /* lists made so far (a new split of one pair list counts) */
  /* Which entries a step skips, as bits in entry order, and each owner
   * block's count (pairs read 1, skips a quarter), made for the lists
   * skip_made and the marks skip_marks (skip_made 0: none): both change
   * only with them, so the eight- and four-pair loops set their lanes up
   * in vectors and count nothing (entry_skip_bits in dem_system.c). */
  uint8_t *entry_skip;
  double *block_count;
  uint64_t skip_made, skip_marks;
  size_t cap_entry_skip, cap_block_count;
  uint64_t ghost_made;  /* the lists the last step packed ghosts for (0: none) */
  uint64_t ghost_steps; /* steps whose pair pass took the shared partners from ghosts */
  size_t cap_entries, cap_defer, cap_threads, cap_blocks, cap_ghosts;
} sd_dem_owned;

/* rows per owner block, as a shift (128) */
#define SD_DEM_OWNER_SHIFT 7

/* doubles per ghost: the packed row, then velocity and spin (3 + 3), padding */
#define SD_DEM_GHOST_DOUBLES (SD_DEM_ROW_DOUBLES + 8)

/* Closing pairs and walls by speed, for the proposal: bin k < last holds
 * closing speeds below 2^(k - 15) m/s (and, but for bin 0, at least half
 * that); the last bin holds the rest, up to the largest closing speed. */
#define SD_DEM_CLOSING_BINS 16
/* The top speed of closing bin k (m/s); the last bin's is the largest closing speed. */
static inline double sd_dem_closing_bin_top(int k, double approach_v) {
  if (k >= SD_DEM_CLOSING_BINS - 1)
    return approach_v;
  double top = 1.0;
  for (int e = k; e < SD_DEM_CLOSING_BINS - 1; e++)
    top *= 0.5;
  return top < approach_v ? top : approach_v;
}

/* What a step found of its contacts and closing pairs, for the proposal. */
typedef struct sd_dem_stats {
  double max_ov;     /* overlap / smaller radius */
  double v_eq2;      /* max over contacts of vn^2 + 2 E_normal / m* */
  double approach_v; /* max closing speed of listed pairs not in contact */
  double approach_t; /* min gap / closing speed of those */
  /* per closing bin: the min gap / closing speed of the pairs and walls in it.
   * The largest speed and the shortest time above may belong to two pairs far
   * apart: taken together they bound the step far below what either pair
   * needs (on the thesis bed ringing down, a grain falling at 1.2 cm/s
   * 30 um above the floor and a slow pair almost touching) */
  double closing_t[SD_DEM_CLOSING_BINS];
  long long contacts;
  /* pairs and walls whose time to contact is at least this are left out of
   * approach_t and closing_t (sd_dem_model.growth_cap; INFINITY: none) */
  double horizon;
} sd_dem_stats;

/* Doubles per particle of the kernel's scratch rows (packed row, force accumulators). */
#define SD_DEM_ROW_DOUBLES 16
#define SD_DEM_FORCE_DOUBLES 8

/* Scratch owned by the caller (grows as needed), and the integrator state. */
typedef struct sd_dem_scratch {
  double *pf; /* per pair, threaded runs: force on i (3), torque on i (3), torque on j (3) */
  double *pe; /* per pair elastic energy (threaded runs that ask for energies) */
  double *vp; /* per particle packed row: position, radius, mass, material, frozen,
                 predicted velocity and spin (SD_DEM_ROW_DOUBLES) */
  double *fk; /* per particle force and torque accumulators (8) */
  struct chunk_sums *chunks; /* per chunk of rows: the sums of the finishing pass */
  /* threaded runs: the work the last step found per chunk of rows and of
   * pairs (for the threads' shares), the shares' bounds */
  double *row_work, *pair_work;
  size_t *bounds;
  size_t row_work_for, pair_work_for; /* the row and pair counts they were measured for */
  size_t cap_pairs, cap_particles, cap_pe, cap_fk, cap_chunks, cap_row_work, cap_pair_work,
      cap_bounds;
  sd_dem_owned owned; /* threaded Hertz steps with a pairs_version */
  /* rows prepared for the next step (see sd_dem_arrays.continues) */
  int prepared;
  size_t prepared_n;
  sd_dem_stats pre; /* of the walls of the rows prepared */
  /* the last step's closing bins (sd_dem_stats.closing_t), over all pairs and
   * walls: what its report's approach_speed and approach_time stand for */
  double closing_t[SD_DEM_CLOSING_BINS];
  double pre_wall_e;
  size_t pre_breaks;
  int primed;     /* 0: the velocities are full-step (start or restart) */
  double dt_prev; /* s */
  /* multi-rate steps (sd_dem_step_rates): the last step's fine step, the
   * rows prepared by such a step, their fast stats, and per-row scratch */
  double dt_fine_prev;
  int prepared_rates;
  sd_dem_stats pre_fast;
  double *acc_prev, *acc_now; /* per row, SD_DEM_FORCE_DOUBLES */
  uint8_t *rate_prev, *rate_now, *rate_mark;
  uint64_t *fast_pairs;
  size_t *fine_rows;
  size_t cap_rate_rows, cap_fast_pairs, cap_acc_prev, cap_acc_now;
  /* bit q % 8 of byte q / 8: pair q skipped (a row coasting, or both frozen),
   * made for the list skip_pairs_version and the marks skip_marks_version of
   * skip_n rows and skip_np pairs (skip_pairs_version 0: none) */
  uint8_t *skip_bits;
  size_t cap_skip, skip_n, skip_np;
  uint64_t skip_pairs_version, skip_marks_version;
} sd_dem_scratch;

typedef struct sd_dem_report {
  double kinetic;         /* J at the full step (translation + rotation) */
  double elastic;         /* J stored in contacts and walls (if asked) */
  double gravity_pe;      /* J: -sum m g.x (if asked) */
  double max_speed;       /* m/s */
  double max_drift_speed; /* m/s: largest |v| of the drift just made (half-step velocity) */
  double max_overlap_rel; /* largest overlap / smaller radius */
  size_t n_moving;        /* particles integrated (not frozen) */
  double force_ratio;     /* mean of min(1, |F_i| / (m_i |g|)) over moving particles (0
                             without g): 1 in free fall, ~0 in static equilibrium */
  int nonfinite;          /* a force or velocity is not finite */
  /* for the step proposal (sd_dem_adaptive_dt) */
  double contact_speed;  /* m/s: max over contacts (pairs and walls) of the impact speed that
                            carries the contact's normal energy, sqrt(vn^2 + 2 E_n / m*) */
  double approach_speed; /* m/s: max closing speed of listed pairs (and walls) not in contact */
  double approach_time;  /* s: min gap / closing speed of those (INFINITY: none) */
  long long contacts;    /* pair and wall contacts */
  size_t n_coasting;     /* rows moved in free flight (the lean pass; counted in n_moving) */
  size_t coast_breaks;   /* coasting rows found touching a wall: the classification's
                            premise failed (never expected; the caller classifies anew) */
} sd_dem_report;

/* Minimum-image vector from row i to row j in the particle fields; returns
 * its squared length (the passes outside the step, which have no packed rows). */
static inline double sd_dem_field_separation(const sd_dem_model *m, const sd_dem_arrays *a,
                                             size_t i, size_t j, double d[3]) {
  d[0] = slsdem_min_image(a->x[j] - a->x[i], m->length[0], m->periodic[0]);
  d[1] = slsdem_min_image(a->y[j] - a->y[i], m->length[1], m->periodic[1]);
  d[2] = slsdem_min_image(a->z[j] - a->z[i], m->length[2], m->periodic[2]);
  return d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
}

/* Fills the pair and wall coefficient tables (Tsuji alpha from each pair's
 * restitution). Returns 0, or < 0 when a restitution cannot be reached. */
int sd_dem_model_prepare(sd_dem_model *m);
void sd_dem_model_free(sd_dem_model *m);
void sd_dem_scratch_free(sd_dem_scratch *s);

static inline double sd_dem_mass(const sd_dem_model *m, double r, int32_t mat) {
  return m->mat[mat].density * (4.0 / 3.0 * 3.14159265358979323846) * r * r * r;
}

/* How far at most any row moved in the step of length dt just taken, whose
 * report is rep: dt times its largest drift speed, with a margin for the
 * rounding of x + dt v and of the periodic wrap (a few ulps of the box's
 * largest coordinate). For the neighbour list's check (host moved_at_most). */
double sd_dem_moved_bound(const sd_dem_model *m, double dt, const sd_dem_report *rep);

/* One velocity-Verlet step of length dt (see above). energies: also fill
 * elastic and gravity_pe. Returns 0 or SLSDEM_ERR_NOMEM. */
int sd_dem_step(const sd_dem_model *m, sd_dem_arrays *a, sd_dem_scratch *s, double dt, int energies,
                sd_dem_report *rep);

/* Multi-rate steps (r-RESPA, Tuckerman et al. 1992, split by pair): rows
 * are coarse or fine; a pair is fast when both its rows are fine. One step of
 * dt kicks every row by dt/2 with its slow force (its pairs that are not
 * fast), and moves the fine rows by `substeps` velocity-Verlet sub-steps of
 * dt / substeps under their fast force (fast pairs, gravity and walls: the
 * coarse rows' gravity and walls are slow), the coarse rows by one drift of
 * dt, then kicks by dt/2 with the slow force at the new positions. Every
 * pair is evaluated once per step at the step's start (slow and fast; each
 * result weighed by its class in the last step and in this one) and the fast
 * ones also at the substeps - 1 inner times. Without damping and friction
 * the scheme is symplectic and time-reversible for fixed classes.
 *
 * The classes of the next step are found in this one: a row is fine when
 * one of its contacts (pair or wall) carries a speed above v_threshold, or
 * a listed pair or wall closes on it faster than v_threshold with a gap that
 * closes within gap_time (the caller sets both from the adaptive rule, so
 * that a slow pair's own step need exceeds the next step). Frozen and
 * coasting rows are coarse. One thread, Hertz law without rolling
 * resistance. */
typedef struct sd_dem_rates {
  int substeps;       /* >= 2 */
  double v_threshold; /* m/s */
  double gap_time;    /* s */
  /* per row, owned by the caller (a field, so that it follows the rows):
   * bit 0 fine in the last step, bit 1 fine in the coming one; updated */
  int32_t *classes;
  /* per row, owned by the caller like classes: a fine row's mean velocity
   * (0..2) and spin (3..5) over its sub-steps of the last step, for the
   * tangential slip of its pairs that were slow there (its last velocity
   * is that of its last sub-step only); written for the fine rows only */
  double *mean_motion[6];
  /* out: the rows that took the fine sub-steps, and the contacts' inputs to
   * the proposal (sd_dem_report's contact_speed and contacts) over the slow
   * pairs and coarse rows alone (the report's are over all, fine sub-steps
   * included). The slow closing pairs need no bound of their own: the
   * classes hold every pair that closes fast and soon among the fine ones. */
  size_t n_fine;
  double slow_contact_speed;
  long long slow_contacts;
} sd_dem_rates;

/* The thresholds of the classes a multi-rate step of length dt makes for
 * the next: a pair is slow there only if its own need (the adaptive rule on
 * it alone, fraction_collision and fraction_rayleigh as for
 * sd_dem_stable_dt_for), taken at the half-period of a loaded contact at
 * rest (0.7794 of the impact time), is at least 1.25 dt, more than that step
 * can grow to (the adaptive proposal grows by at most 1.2 per step). A contact's need
 * falls with its speed, so the bound is a speed, found by bisection on the
 * rule (which the Rayleigh cap may flatten); a closing pair's need is the
 * longer of half its time to contact (from the next step's start, dt later)
 * and its impact's. Sets v_threshold and gap_time. */
void sd_dem_rate_thresholds(const sd_dem_model *m, const double *rmin, double fraction_collision,
                            double fraction_rayleigh, double dt, sd_dem_rates *r);

/* One multi-rate step of length dt (see above; energies as sd_dem_step).
 * Returns 0, SLSDEM_ERR_NOMEM, or SLSDEM_ERR_INVALID for a model it does not
 * support (threads > 1, the linear law, rolling resistance). */
int sd_dem_step_rates(const sd_dem_model *m, sd_dem_arrays *a, sd_dem_scratch *s, double dt,
                      sd_dem_rates *r, int energies, sd_dem_report *rep);

/* Largest stable step: fraction_collision x Hertz collision time at the
 * impact speed v_impact between the two smallest particles, capped by
 * fraction_rayleigh x the Rayleigh time of the smallest particle (Hertz);
 * fraction_collision x the linear contact time (linear law). */
double sd_dem_stable_dt(const sd_dem_model *m, const sd_dem_arrays *a, double v_impact,
                        double fraction_collision, double fraction_rayleigh);
/* The same from the smallest radius of each material (rmin[n_materials],
 * INFINITY where a material has no particle; sd_dem_min_radii fills it), so
 * that a proposal made at every sub-step costs O(materials). A non-finite
 * fraction_rayleigh means no Rayleigh cap. */
void sd_dem_min_radii(const sd_dem_model *m, const sd_dem_arrays *a, double *rmin);
double sd_dem_stable_dt_for(const sd_dem_model *m, const double *rmin, double v_impact,
                            double fraction_collision, double fraction_rayleigh);
double sd_dem_overlap_speed_for(const sd_dem_model *m, const double *rmin, double overlap_rel);
/* The step a listed pair (or wall) closing at v_closing, time_to_contact
 * from contact, allows (the adaptive rule): either its gap does not close
 * within the step, or the step resolves the impact it leads to,
 * max(time_to_contact / 2, fraction_collision t_c(v_closing)). */
double sd_dem_closing_dt(const sd_dem_model *m, const double *rmin, double time_to_contact,
                         double v_closing, double fraction_collision, double fraction_rayleigh);
/* Speed a Hertz pair of the smallest particles would reach from an overlap of
 * overlap_rel x their radius (energy 8/15 E* sqrt(R*) delta^(5/2) = m* v^2/2):
 * after an insertion with overlaps, the step must follow it. */
/* Largest overlap / smaller radius over the pair list and the walls now. */
double sd_dem_max_overlap(const sd_dem_model *m, const sd_dem_arrays *a);
double sd_dem_overlap_speed(const sd_dem_model *m, const sd_dem_arrays *a, double overlap_rel);

/* Freezes particles deeper than depth below the local surface (highest top,
 * in a column of width column and its neighbour columns, of the particles
 * that touch another one or a wall, or are frozen) that move slower than
 * speed and are supported (they touch another particle or a wall, and their
 * net force of the last step is below force_ratio times their weight), and
 * thaws frozen ones that are no longer deep. Frozen rows
 * keep zero velocity and are skipped by the integrator; pairs of two frozen
 * rows are skipped by the force loop. Call it after a step (the forces must be
 * those of the present positions). Returns the frozen count (0 also when out
 * of memory: nothing changes then). */
size_t sd_dem_update_frozen(const sd_dem_model *m, sd_dem_arrays *a, double depth, double column,
                            double speed, double force_ratio);

/* Free flight. Marks in coast[] (a->n entries) the rows that cannot touch
 * anything while the marks hold: until the pair list is next rebuilt (no row
 * moves more than skin / 2 from where it was at the last build, what the
 * neighbour check guarantees), and, when reach > 0, while no row has moved
 * more than reach since the marking (the caller tracks it, from
 * sd_dem_report.max_drift_speed, and marks anew before it could). Let lim be
 * the smaller of the two distances. A marked row is not frozen, is farther
 * than lim from every wall (no blade), has no listed pair in contact, and no
 * listed pair within 2 lim (gap) that is closing or whose partner is not
 * marked. Two marked partners feel the same gravity and nothing else, so
 * their separation changes linearly and, not closing now, never shrinks; an
 * unmarked partner farther than 2 lim cannot close the gap, nor can a pair
 * not listed. sd_dem_step then moves these rows exactly as the full pass
 * would (force m g, no torque) in a lean pass, skips their pairs, and gives
 * the same bits as without marks. Zeroes the tangential history of the pairs
 * it takes out (the full pass releases the spring of a pair not in
 * contact). Call it with the velocities as the last step left them. Returns
 * the marked count. */
size_t sd_dem_mark_coasting(const sd_dem_model *m, sd_dem_arrays *a, double skin, double reach,
                            uint8_t *coast);

/* Rows whose centre is farther than their radius outside an open side.
 * Fills rows (capacity a->n) and returns how many. */
size_t sd_dem_outside_open(const sd_dem_model *m, const sd_dem_arrays *a, int64_t *rows);

#endif
