/* The scatter of a block of contacts after the kernel, FL_LANES contacts at
 * a time: one body for every vector width. dem_system.c includes this file
 * once per instruction set, after it has defined FL_FLUSH_BODY and FL_FLUSH
 * (the names of the body and of its specialisation), FL_TARGET, FL_LANES,
 * FL_V, FL_ROW (a force row of SD_DEM_FORCE_DOUBLES doubles in registers),
 * FL(name) (the width's primitives of finish_lanes.h and kernel,
 * flip, to_rows, row_load, row_store, row_add, row_neg0) and FL_CMP. It
 * undefines them at its end. It also defines, as FL(name), what the pair
 * loop shares with the scatter: group_rows, add_rows and note_maxima.
 *
 * block_flush for a block of pairs summed into F (sink->F, no rates): the
 * kernel, then each contact's force and torques added into its rows in
 * block order, as add_on_i and add_on_j do: both rows, or with `owned` the
 * rows of its side (sd_dem_owned; the springs stored by spring_store). The
 * rows are added as vectors (the unused lanes add -0.0, which leaves every
 * value as it is), and a run of contacts on one row i is summed in a
 * register: the same additions in the same order. */
/* ri[l], rj[l]: what contact l of a group adds into its row i and its row
 * j, from the force on i f (on j: -f), the torques ti, tj (read with rot)
 * and -0.0 where nothing is added (fj -= f is fj += -f, the sign bit
 * flipped: -0.0 for 0.0, as the scalar code gives). */
FL_TARGET static inline __attribute__((always_inline)) void
FL(group_rows)(const FL_V f[3], const FL_V ti[3], const FL_V tj[3], int rot, FL_ROW ri[FL_LANES],
               FL_ROW rj[FL_LANES]) {
  FL_V on_i[8], on_j[8]; /* component c of what the lanes add */
  for (int c = 0; c < 3; c++) {
    on_i[c] = f[c];
    on_j[c] = FL(flip)(f[c]);
  }
  for (int c = 3; c < 8; c++)
    on_i[c] = on_j[c] = FL(set1)(-0.0);
  if (rot)
    for (int c = 0; c < 3; c++) {
      on_i[3 + c] = ti[c];
      on_j[3 + c] = tj[c];
    }
  FL(to_rows)(on_i, ri);
  FL(to_rows)(on_j, rj);
}

/* The contacts in lanes `lanes` of a group (rows i[l], j[l]) added into
 * both their rows in lane order, as add_pair does: a run of contacts on one
 * row i is summed in *acc, the row *row (SIZE_MAX: none; the caller stores
 * the last run). The same additions in the same order as one at a time in
 * memory: j != i, so a row j is never the row in acc. */
FL_TARGET static inline __attribute__((always_inline)) void
FL(add_rows)(double *F, const FL_ROW ri[FL_LANES], const FL_ROW rj[FL_LANES], const size_t *i,
             const size_t *j, unsigned lanes, FL_ROW *acc, size_t *row) {
  for (; lanes; lanes &= lanes - 1u) {
    const int l = __builtin_ctz(lanes);
    if (i[l] != *row) {
      if (*row != SIZE_MAX)
        FL(row_store)(F + FK * *row, *acc);
      *row = i[l];
      *acc = FL(row_load)(F + FK * *row);
    }
    *acc = FL(row_add)(*acc, ri[l]);
    double *fj = F + FK * j[l];
    FL(row_store)(fj, FL(row_add)(FL(row_load)(fj), rj[l]));
  }
}

/* The largest v_eq^2 and overlap of the lanes into st's. */
FL_TARGET static inline __attribute__((always_inline)) void
FL(note_maxima)(step_stats *st, FL_V v_eq2, FL_V max_ov) {
  double lanes_v[FL_LANES], lanes_o[FL_LANES];
  FL(storeu)(lanes_v, v_eq2);
  FL(storeu)(lanes_o, max_ov);
  for (int l = 0; l < FL_LANES; l++) {
    if (lanes_v[l] > st->v_eq2)
      st->v_eq2 = lanes_v[l];
    if (lanes_o[l] > st->max_ov)
      st->max_ov = lanes_o[l];
  }
}

FL_TARGET static inline __attribute__((always_inline)) void
FL_FLUSH_BODY(const sd_dem_model *m, contact_block *b, sd_dem_arrays *a, int rot, int hist_on,
              double dt_hist, pair_sink *sink, step_stats *st, const int owned) {
  enum { W = FL_LANES };
  const int n = b->n;
  if (n == 0)
    return;
  /* whole vectors: the lanes past n hold earlier contacts of this step or
   * zeros (the pair loop), are computed and not read; the kernel's scalar
   * remainder was among its hottest instructions (perf annotate) */
  b->n = (n + W - 1) & ~(W - 1);
  FL(kernel)(b, m->clamp, rot, hist_on, dt_hist);
  b->n = n;
  if (hist_on && owned)
    for (int k = 0; k < n; k++)
      spring_store(a, sink, b->q[k], b->side[k], b->hx[k], b->hy[k], b->hz[k]);
  else if (hist_on)
    for (int k = 0; k < n; k++) {
      size_t q = b->q[k];
      a->hx[q] = b->hx[k];
      a->hy[q] = b->hy[k];
      a->hz[q] = b->hz[k];
    }
  double *F = sink->F;
  FL_V v_eq2 = FL(set1)(st->v_eq2), max_ov = FL(set1)(st->max_ov);
  FL_ROW acc = FL(row_neg0)();
  size_t row = SIZE_MAX; /* the row summed in acc */
  double energy = sink->energy;
  long long counted = 0; /* a shared pair counts once: on the side of its i */
  for (int k0 = 0; k0 < n; k0 += W) {
    const int cnt = n - k0 < W ? n - k0 : W;
    const unsigned live = cnt == W ? (1u << W) - 1u : (1u << cnt) - 1u;
    /* the largest speed and overlap: a maximum, the same in any order */
    FL_V w = FL(loadu)(b->veq2 + k0), o = FL(loadu)(b->ov + k0);
    v_eq2 = FL(blend)(live & FL_CMP(w, v_eq2, _CMP_GT_OQ), v_eq2, w);
    max_ov = FL(blend)(live & FL_CMP(o, max_ov, _CMP_GT_OQ), max_ov, o);
    /* ri[l]: what contact k0 + l adds to its row i, rj[l] to its row j
     * (the block's lanes past n are read, not used) */
    FL_V f[3] = {FL(loadu)(b->fx + k0), FL(loadu)(b->fy + k0), FL(loadu)(b->fz + k0)};
    FL_V ti[3], tj[3];
    if (rot) {
      ti[0] = FL(loadu)(b->tix + k0);
      ti[1] = FL(loadu)(b->tiy + k0);
      ti[2] = FL(loadu)(b->tiz + k0);
      tj[0] = FL(loadu)(b->tjx + k0);
      tj[1] = FL(loadu)(b->tjy + k0);
      tj[2] = FL(loadu)(b->tjz + k0);
    }
    FL_ROW ri[W], rj[W];
    FL(group_rows)(f, ti, tj, rot, ri, rj);
    if (!owned) {
      FL(add_rows)(F, ri, rj, b->i + k0, b->j + k0, live, &acc, &row);
      if (sink->energies)
        for (int l = 0; l < cnt; l++)
          energy += b->e[k0 + l];
      counted += cnt;
      continue;
    }
    for (int l = 0; l < cnt; l++) {
      const int k = k0 + l;
      /* the rows of its side, each added in memory */
      const unsigned side = b->side[k];
      if (side & 1u) {
        double *fi = F + FK * b->i[k];
        FL(row_store)(fi, FL(row_add)(FL(row_load)(fi), ri[l]));
        energy += sink->energies ? b->e[k] : 0.0;
        counted++;
      }
      if (side & 2u) {
        double *fj = F + FK * b->j[k];
        FL(row_store)(fj, FL(row_add)(FL(row_load)(fj), rj[l]));
      }
    }
  }
  if (row != SIZE_MAX)
    FL(row_store)(F + FK * row, acc);
  sink->energy = energy;
  FL(note_maxima)(st, v_eq2, max_ov);
  st->contacts += counted;
  b->n = 0;
}

/* FL_FLUSH_BODY, specialised: one thread's pairs (both sides), or an owner
 * list's. */
FL_TARGET static void FL_FLUSH(const sd_dem_model *m, contact_block *b, sd_dem_arrays *a, int rot,
                               int hist_on, double dt_hist, pair_sink *sink, step_stats *st,
                               int owned) {
  if (owned)
    FL_FLUSH_BODY(m, b, a, rot, hist_on, dt_hist, sink, st, 1);
  else
    FL_FLUSH_BODY(m, b, a, rot, hist_on, dt_hist, sink, st, 0);
}

/* the parameters are the next inclusion's to define */
#undef FL_LANES
#undef FL_FLUSH_BODY
#undef FL_FLUSH
#undef FL_TARGET
#undef FL_V
#undef FL_ROW
#undef FL
#undef FL_CMP
