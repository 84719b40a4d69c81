/* Pair store and shared neighbour list.
 *
 * The neighbour list holds each unordered pair of particles whose surfaces
 * are closer than reach + skin, found with a cell list (O(N)). Per-pair
 * fields are aligned with the list and keyed by the pair of global ids, so
 * their values follow the pair across rebuilds (a pair that leaves the list
 * loses its state: it is no longer in contact).
 */
#ifndef SD_PAIRS_H
#define SD_PAIRS_H

#include "particles.h"
#include <slsdem/host.h>

typedef struct sd_pairs {
  sd_field_set set;         /* per-pair fields; set.n is the number of pairs */
  slsdem_pair *list;        /* local rows, valid until the particle order changes */
  int64_t *gid_lo, *gid_hi; /* the key of each pair, gid_lo < gid_hi */
  size_t cap_list;
} sd_pairs;

typedef struct sd_neighbour {
  double skin;  /* m */
  double reach; /* m: largest surface gap any module asked for */
  /* positions, radii and ids at the last rebuild, to decide when to rebuild */
  double *x0, *y0, *z0, *r0;
  int64_t *id0;
  size_t n0;
  int64_t builds;
  /* largest displacement (+ radius growth) seen at the last check, and how
   * much it grew over the check before: the next check is assumed to grow as
   * much (and a quarter more: a step that grows), so the list is rebuilt one
   * step early rather than one step late
   * (large steps of grains in free flight) */
  double disp_last, disp_growth;
  /* what the modules that move rows said of their hooks since the last scan
   * (sd_neighbour_moved): the sum of their bounds, the last one, and whether
   * every change since the scan had one. While disp_last + moved_since plus a
   * quarter more than the last hook's bound stays within skin / 2, no row can
   * have moved too far, and the rows are not read */
  double moved_since, moved_last;
  int64_t moved_reports; /* hooks that gave a bound since the last scan */
  int moved_known;       /* 0: a change since the last scan had none */
  int skipped;           /* a check since the last scan was skipped */
  int64_t checks_scanned, checks_skipped;
  /* box of the last build, for minimum-image displacements */
  double length[3];
  int periodic[3];
  /* cell-list scratch: cell_head[c]..cell_head[c+1] indexes cell_next, which
   * lists the rows of cell c (a counting sort of the rows by cell) */
  int64_t *cell_head, *cell_next;
  size_t n_cells_cap, n_next_cap;
  /* rows in cell order: coordinates, radius, row, gid (locality of the search) */
  double *sx, *sy, *sz, *sr;
  int64_t *srow, *sgid, *scell;
  size_t n_sorted_cap;
  /* carry-over scratch: open-addressing table of the previous keys */
  int64_t *hash;
  size_t hash_cap;
  /* scratch of the touching-first order: the pairs that do not touch */
  slsdem_pair *apart;
  int64_t *apart_lo, *apart_hi;
  size_t apart_cap;
  size_t touching; /* pairs of the last build that touched then (listed first) */
  /* 0: cell edge from the median particle's cutoff (default); 1: from the
   * largest cutoff (the textbook choice, kept for comparison) */
  int bin_by_largest;
  /* last cell size and count, for benchmarks and logs */
  double cell_size[3];
  int64_t n_cells[3];
  char why[256]; /* reason of the last failure */
} sd_neighbour;

void sd_pairs_free(sd_pairs *pairs);
int sd_neighbour_init(sd_neighbour *nb, double skin);
void sd_neighbour_free(sd_neighbour *nb);
/* 1 if some particle moved more than skin/2 since the last build (minimum
 * image on periodic axes; a radius growth counts as displacement), or the
 * particle count or row order changed, or nothing was built yet; else 0. */
int sd_neighbour_needs_rebuild(sd_neighbour *nb, const sd_particles *p);
/* A hook moved no particle's centre by more than distance (m), changed no
 * radius and no row. */
void sd_neighbour_moved(sd_neighbour *nb, double distance);
/* Rows, positions or radii changed by an unknown amount: the next check reads
 * the rows. */
void sd_neighbour_moved_unknown(sd_neighbour *nb);
/* Rebuilds the list and carries pair-field values over by gid key (hash,
 * O(pairs)); a new pair gets each field's initial value. Cutoff of a pair:
 * r_i + r_j + reach + skin. A periodic axis must be at least two of the
 * largest cutoffs long: otherwise SLSDEM_ERR_INVALID with the reason in
 * nb->why. */
int sd_neighbour_build(sd_neighbour *nb, const sd_particles *p, const slsdem_scene *scene,
                       sd_pairs *pairs);
/* Reference O(N^2) search for tests: fills pairs->list and keys only. */
int sd_neighbour_brute_force(const sd_particles *p, const slsdem_scene *scene, double cutoff_gap,
                             sd_pairs *pairs);

#endif
