/* The pair loop over FL_LANES listed pairs at a time: one body for every
 * vector width. dem_system.c includes this file once per instruction set,
 * after it has defined FL_PAIRS_BODY and FL_PAIRS (the names of the body and
 * of its specialisations), FL_TARGET, FL_LANES, FL_V and FL(name), the
 * width's primitives of finish_lanes.h and rows, min_image, compress,
 * compress_u64, compress_seq, maskload, mat_of, FL_CMP, FL_PAIRS_FLUSH (the
 * width's kernel and scatter, flush_lanes.h), FL_ROW and what flush_lanes.h
 * shares (group_rows, add_rows, note_maxima), the width's contact law
 * FL(law) (contact_law.h) and FL_DIRECT_MIN. Masks are bits. It undefines
 * them at its end.
 *
 * hertz_pairs for pairs [q0, q1) of the list of one thread summed into F
 * (sink->F, no rates), or with `owned` for entries [q0, q1) of an owner list
 * (list: 4 q + sides, sd_dem_owned; the partners of shared entries from
 * their ghosts when sink->ghost; block_cost as hertz_pairs), FL_LANES listed
 * pairs at a time (b zeroed by the caller: a width whose flush computes
 * whole vectors reads the lanes past a block's contacts). Their rows are
 * read as the rows of a block and transposed; separation, contact test,
 * spring release and the test of the approach notes are computed in lanes
 * with the scalar code's operations in its order; the contacts are
 * compressed into the block. A pair passing the vector test of
 * note_approach (taken with the notes as they were before the lanes, so a
 * superset: the notes only tighten) is noted by the scalar code; the notes
 * are minima and maxima, the same in any order. The constants of a pair of
 * another radius or material are taken by memo_consts. Why: the scalar loop
 * was bound by its instruction count, as the finishing pass was (module
 * README, "Particle passes").
 *
 * A group with FL_DIRECT_MIN or more lanes in contact skips the block: the
 * contact law runs on the lanes in registers (all of them; the others'
 * results are dropped) and the results are added into the rows. Why: each
 * contact through the block is stored compressed, loaded by the kernel,
 * stored again and loaded by the scatter. With fewer lanes in contact the
 * law's idle lanes cost more than the block's round trip. On the thesis
 * bed at 19.9 ms (dense_compare.sh), 4 and 5 of 8 were the best of 3, 4,
 * 5, 6 and 8, 3 % faster than 8 of 8 alone; with 4 lanes, 2 to 4 were
 * within the noise (SD_DEM_DIRECT8, SD_DEM_DIRECT4 in dem_system.c). */
FL_TARGET static inline __attribute__((always_inline)) size_t
FL_PAIRS_BODY(const sd_dem_model *m, sd_dem_arrays *a, const double *P, const uint64_t *list,
              size_t q0, size_t q1, double dt_hist, contact_block *b, pair_sink *sink,
              step_stats *st, double *block_cost, const int rot, const int hist_on,
              const int owned) {
  enum { W = FL_LANES };
  const unsigned all = (1u << W) - 1u;
  size_t skipped = 0;
  block_tally tally = {SIZE_MAX, 0.0};
  const uint8_t *coast = a->coast;
  const int32_t *frozen = a->frozen;
  pair_memo memo;
  memo_init(&memo);
  const double margin = 1.0 + 1e-9; /* note_approach's */
  const FL_V zero = FL(zero)();
  /* the largest v_eq^2 and overlap of the groups taken directly */
  FL_V v_eq2 = FL(set1)(st->v_eq2), max_ov = FL(set1)(st->max_ov);
  for (size_t e = q0; e < q1; e += W) {
    const int cnt = q1 - e < W ? (int)(q1 - e) : W;
    const unsigned live = cnt == W ? all : (1u << cnt) - 1u;
    const double *pi[W], *pj[W];
    uint64_t ii[W], jj[W], qq[W];
    unsigned char sides[W];
    unsigned skip = 0;
    unsigned shared = 0; /* lanes of a pair shared with another thread */
    if (sink->skip_bits || (!owned && !coast && !frozen)) {
      /* the skips as bits (or none, one thread's list): the rows of the
       * lanes in vectors, the prefetches as the loop below makes them; an
       * owner list (no ghosts) takes its pairs' rows in entry order, each
       * lane's pair and side from its entry, its blocks counted with the
       * bits (entry_skip_bits) */
      const slsdem_pair *rows = owned ? sink->entry_pairs : a->pairs;
      if (sink->skip_bits) {
        const uint8_t *sb = sink->skip_bits + (e >> 3);
        skip = ((unsigned)sb[0] | (unsigned)sb[1] << 8) >> (e & 7u) & live;
        if (skip == live) { /* all skipped (a frozen deep bed, grains in free flight) */
          skipped += (size_t)cnt;
          continue;
        }
      }
      FL(pair_rows)(rows + e, live, skip, P, pi, pj, ii, jj);
      if (owned)
        for (int l = 0; l < W; l++) {
          const uint64_t v = l < cnt ? list[e + (size_t)l] : 3u; /* past the range: side 3 */
          qq[l] = v >> 2;
          sides[l] = (unsigned char)(v & 3u);
          shared |= (unsigned)((v & 3u) != 3u) << l;
        }
      const size_t ahead = e + PREFETCH_AHEAD;
      for (size_t el = ahead; el < ahead + (size_t)cnt && el < q1; el++) {
        const double *pa = P + PK * (size_t)rows[el].j;
        __builtin_prefetch(pa);
        __builtin_prefetch(pa + 8);
      }
    } else {
      for (int l = cnt; l < W; l++) { /* past the range: lanes that read a zero row */
        pi[l] = pj[l] = zero_row;
        ii[l] = jj[l] = qq[l] = 0;
        sides[l] = 3u;
      }
      for (int l = 0; l < cnt; l++) {
        const size_t el = e + (size_t)l;
        const size_t q = owned ? (size_t)(list[el] >> 2) : el;
        const unsigned side = owned ? (unsigned)(list[el] & 3u) : 3u;
        /* an owner list's rows in entry order: no load through q */
        const slsdem_pair *rows = owned ? sink->entry_pairs : a->pairs;
        size_t i = (size_t)rows[el].i, j = (size_t)rows[el].j;
        if (el + PREFETCH_AHEAD < q1) { /* both lines of the row */
          const double *pa = P + PK * (size_t)rows[el + PREFETCH_AHEAD].j;
          __builtin_prefetch(pa);
          __builtin_prefetch(pa + 8);
        }
        /* coasting: apart and not closing; both frozen: skipped, rows not read
         * (selects, not branches: the test is a coin toss in a freezing bed) */
        const unsigned sk = pair_skipped(coast, frozen, i, j);
        skip |= sk << l;
        pi[l] = sk ? zero_row : P + PK * i;
        pj[l] = sk ? zero_row : P + PK * j;
        ii[l] = i;
        jj[l] = j;
        if (!owned)
          continue;
        qq[l] = q;
        sides[l] = (unsigned char)side;
        shared |= (side != 3u) << l;
        if (block_cost)
          tally_add(&tally, block_cost, i, j, side, (int)sk);
        if (sink->ghost && side != 3u && !sk) { /* the partner's copy */
          const double *g = sink->ghost + SD_DEM_GHOST_DOUBLES * sink->entry_slot[el];
          if (side == 1u)
            pj[l] = g;
          else
            pi[l] = g;
        }
      }
    }
    skipped += (size_t)__builtin_popcount(skip);
    /* the springs of the lanes at one place: pairs [e, e + W), or in an
     * owner list, when the lanes are one thread's alone and their pairs
     * follow each other (entries keep the list's order: often so) */
    size_t spring0 = e;
    int springs_run = 1;
    if (owned) {
      spring0 = (size_t)qq[0];
      springs_run = !shared && (size_t)qq[cnt - 1] - spring0 == (size_t)(cnt - 1);
    }
    const unsigned act = live & ~skip;
    if (!act)
      continue;
    /* xi[c], xj[c]: x, y, z, r, half-step spin (3), half-step vx of the rows i, j */
    FL_V xi[8], xj[8];
    FL(rows)(pi, 0, xi);
    FL(rows)(pj, 0, xj);
    const FL_V dx = FL(min_image)(FL(sub)(xj[0], xi[0]), m->length[0], m->periodic[0]);
    const FL_V dy = FL(min_image)(FL(sub)(xj[1], xi[1]), m->length[1], m->periodic[1]);
    const FL_V dz = FL(min_image)(FL(sub)(xj[2], xi[2]), m->length[2], m->periodic[2]);
    const FL_V d2 = FL(add)(FL(add)(FL(mul)(dx, dx), FL(mul)(dy, dy)), FL(mul)(dz, dz));
    const FL_V rs = FL(add)(xi[3], xj[3]);
    const FL_V rs2 = FL(mul)(rs, rs);
    /* in contact: !(d2 >= rs^2) and d2 != 0, as the scalar test */
    const unsigned touch = act & FL_CMP(d2, rs2, _CMP_NGE_UQ) & FL_CMP(d2, zero, _CMP_NEQ_UQ);
    const unsigned apart = act & ~touch;
    /* vi[c], vj[c]: predicted velocity (3) and spin (3), half-step vy, vz */
    FL_V vi[8], vj[8];
    FL(rows)(pi, PK_VP, vi);
    FL(rows)(pj, PK_VP, vj);
    const FL_V rvx = FL(sub)(vi[0], vj[0]), rvy = FL(sub)(vi[1], vj[1]),
               rvz = FL(sub)(vi[2], vj[2]);
    if (apart) {
      const unsigned lost = apart & FL_CMP(d2, rs2, _CMP_GE_OQ);
      if (hist_on && lost && !springs_run) { /* contact lost: spring released */
        for (unsigned left = lost; left; left &= left - 1u) {
          int l = __builtin_ctz(left);
          spring_store(a, sink, (size_t)qq[l], sides[l], 0.0, 0.0, 0.0);
        }
      } else if (hist_on && lost) {
        FL(maskstore)(a->hx + spring0, lost, zero);
        FL(maskstore)(a->hy + spring0, lost, zero);
        FL(maskstore)(a->hz + spring0, lost, zero);
      }
      const unsigned away = apart & FL_CMP(d2, zero, _CMP_GT_OQ);
      if (away) {
        const FL_V dot = FL(add)(FL(add)(FL(mul)(dx, rvx), FL(mul)(dy, rvy)), FL(mul)(dz, rvz));
        const FL_V av = FL(set1)(st->approach_v);
        const unsigned speed = FL_CMP(FL(mul)(FL(mul)(dot, dot), FL(set1)(margin)),
                                      FL(mul)(FL(mul)(av, av), d2), _CMP_GT_OQ);
        const FL_V reach =
            FL(mul)(FL(mul)(FL(mul)(FL(set1)(2.0), dot), FL(set1)(st->horizon)), FL(set1)(margin));
        const unsigned near = FL_CMP(FL(sub)(d2, rs2), reach, _CMP_NGE_UQ);
        unsigned note = away & FL_CMP(dot, zero, _CMP_GT_OQ) & (speed | near);
        if (note) {
          double ldx[W], ldy[W], ldz[W], ld2[W], lrs[W];
          FL(storeu)(ldx, dx);
          FL(storeu)(ldy, dy);
          FL(storeu)(ldz, dz);
          FL(storeu)(ld2, d2);
          FL(storeu)(lrs, rs);
          for (; note; note &= note - 1u) {
            int l = __builtin_ctz(note);
            note_approach(st, ldx[l], ldy[l], ldz[l], ld2[l], lrs[l], pi[l] + PK_VP, pj[l] + PK_VP);
          }
        }
      }
    }
    if (!touch)
      continue;
    /* the constants: the memo's for all (a monodisperse bed), else pair by pair */
    unsigned same =
        FL_CMP(xi[3], FL(set1)(memo.ri), _CMP_EQ_OQ) & FL_CMP(xj[3], FL(set1)(memo.rj), _CMP_EQ_OQ);
    if (m->n_materials > 1) /* one material: every pair's is the memo's */
      same &= FL_CMP(FL(mat_of)(a->mat, ii), FL(set1)((double)memo.mi), _CMP_EQ_OQ) &
              FL_CMP(FL(mat_of)(a->mat, jj), FL(set1)((double)memo.mj), _CMP_EQ_OQ);
    const int added = __builtin_popcount(touch);
    if (added >= FL_DIRECT_MIN && (same & touch) == touch && !shared && springs_run) {
      /* most lanes in contact, of the memo's constants, both sides, the
       * springs at one place: the contact law on the lanes as they are (on
       * all: the others' results are not used) and its results added into
       * the rows, after the block's contacts (the list's order) */
      if (b->n)
        FL_PAIRS_FLUSH(m, b, a, rot, hist_on, dt_hist, sink, st, owned);
      FL_V in[CL_IN_COUNT], out[CL_OUT_COUNT];
      in[CL_IN_DX] = dx;
      in[CL_IN_DY] = dy;
      in[CL_IN_DZ] = dz;
      in[CL_IN_D2] = d2;
      in[CL_IN_RI] = xi[3];
      in[CL_IN_RJ] = xj[3];
      in[CL_IN_KN] = FL(set1)(memo.k.kn);
      in[CL_IN_CN] = FL(set1)(memo.k.cn);
      in[CL_IN_KT] = FL(set1)(memo.k.kt);
      in[CL_IN_CT] = FL(set1)(memo.k.ct);
      in[CL_IN_MU] = FL(set1)(memo.k.mu);
      in[CL_IN_MS] = FL(set1)(memo.k.m_star);
      in[CL_IN_V] = rvx;
      in[CL_IN_V + 1] = rvy;
      in[CL_IN_V + 2] = rvz;
      for (int c = 0; c < 3; c++) /* read with rot */
        in[CL_IN_WI + c] = vi[3 + c], in[CL_IN_WJ + c] = vj[3 + c];
      if (hist_on) {
        in[CL_IN_U] = FL(sub)(xi[7], xj[7]);
        in[CL_IN_U + 1] = FL(sub)(vi[6], vj[6]);
        in[CL_IN_U + 2] = FL(sub)(vi[7], vj[7]);
        for (int c = 0; c < 3; c++) { /* the half-step spins, from the rows */
          in[CL_IN_UI + c] = rot ? xi[4 + c] : zero;
          in[CL_IN_UJ + c] = rot ? xj[4 + c] : zero;
        }
        in[CL_IN_H] = FL(maskload)(touch, a->hx + spring0);
        in[CL_IN_H + 1] = FL(maskload)(touch, a->hy + spring0);
        in[CL_IN_H + 2] = FL(maskload)(touch, a->hz + spring0);
      }
      FL(law)(in, out, m->clamp, rot, hist_on, FL(set1)(dt_hist));
      if (hist_on) {
        FL(maskstore)(a->hx + spring0, touch, out[CL_OUT_H]);
        FL(maskstore)(a->hy + spring0, touch, out[CL_OUT_H + 1]);
        FL(maskstore)(a->hz + spring0, touch, out[CL_OUT_H + 2]);
      }
      FL_ROW ri[W], rj[W], acc = FL(row_neg0)();
      size_t row = SIZE_MAX;
      FL(group_rows)(out + CL_OUT_F, out + CL_OUT_TI, out + CL_OUT_TJ, rot, ri, rj);
      FL(add_rows)(sink->F, ri, rj, ii, jj, touch, &acc, &row);
      FL(row_store)(sink->F + FK * row, acc);
      if (sink->energies) {
        double e_lanes[W];
        FL(storeu)(e_lanes, out[CL_OUT_E]);
        for (unsigned left = touch; left; left &= left - 1u)
          sink->energy += e_lanes[__builtin_ctz(left)];
      }
      st->contacts += added;
      const FL_V w = out[CL_OUT_VEQ2], o = out[CL_OUT_OV];
      v_eq2 = FL(blend)(touch & FL_CMP(w, v_eq2, _CMP_GT_OQ), v_eq2, w);
      max_ov = FL(blend)(touch & FL_CMP(o, max_ov, _CMP_GT_OQ), max_ov, o);
      continue;
    }
    if (b->n > CB - 8)
      FL_PAIRS_FLUSH(m, b, a, rot, hist_on, dt_hist, sink, st, owned);
    const int k = b->n;
    if (owned) {
      FL(compress_u64)(b->q + k, touch, qq);
      int t = k;
      for (unsigned left = touch; left; left &= left - 1u, t++)
        b->side[t] = sides[__builtin_ctz(left)];
    } else {
      FL(compress_seq)(b->q + k, touch, e);
    }
    FL(compress_u64)(b->i + k, touch, ii);
    FL(compress_u64)(b->j + k, touch, jj);
    /* the rate stays unset: no rates here */
    FL(compress)(b->dx + k, touch, dx);
    FL(compress)(b->dy + k, touch, dy);
    FL(compress)(b->dz + k, touch, dz);
    FL(compress)(b->d2 + k, touch, d2);
    FL(compress)(b->ri + k, touch, xi[3]);
    FL(compress)(b->rj + k, touch, xj[3]);
    if ((same & touch) == touch) {
      FL(storeu)(b->kn + k, FL(set1)(memo.k.kn));
      FL(storeu)(b->cn + k, FL(set1)(memo.k.cn));
      FL(storeu)(b->kt + k, FL(set1)(memo.k.kt));
      FL(storeu)(b->ct + k, FL(set1)(memo.k.ct));
      FL(storeu)(b->mu + k, FL(set1)(memo.k.mu));
      FL(storeu)(b->ms + k, FL(set1)(memo.k.m_star));
    } else {
      int t = k;
      for (unsigned left = touch; left; left &= left - 1u, t++) {
        int l = __builtin_ctz(left);
        (void)memo_consts(m, &memo, pi[l][3], pj[l][3], a->mat[ii[l]], a->mat[jj[l]]);
        block_consts(b, t, &memo.k);
      }
    }
    FL(compress)(b->v[0] + k, touch, rvx);
    FL(compress)(b->v[1] + k, touch, rvy);
    FL(compress)(b->v[2] + k, touch, rvz);
    if (rot)
      for (int c = 0; c < 3; c++) {
        FL(compress)(b->wi[c] + k, touch, vi[3 + c]);
        FL(compress)(b->wj[c] + k, touch, vj[3 + c]);
      }
    if (hist_on && !springs_run) { /* the springs of the listed pairs, one by one */
      int t = k;
      for (unsigned left = touch; left; left &= left - 1u, t++) {
        size_t q = (size_t)qq[__builtin_ctz(left)];
        b->hx[t] = a->hx[q];
        b->hy[t] = a->hy[q];
        b->hz[t] = a->hz[q];
      }
    } else if (hist_on) {
      FL(compress)(b->hx + k, touch, FL(maskload)(live, a->hx + spring0));
      FL(compress)(b->hy + k, touch, FL(maskload)(live, a->hy + spring0));
      FL(compress)(b->hz + k, touch, FL(maskload)(live, a->hz + spring0));
    }
    if (hist_on) {
      /* the half-step velocities and spins from the rows (row_prepare; a
       * partner's ghost is a copy of its row) */
      FL(compress)(b->u[0] + k, touch, FL(sub)(xi[7], xj[7]));
      FL(compress)(b->u[1] + k, touch, FL(sub)(vi[6], vj[6]));
      FL(compress)(b->u[2] + k, touch, FL(sub)(vi[7], vj[7]));
      if (rot)
        for (int c = 0; c < 3; c++) {
          FL(compress)(b->ui[c] + k, touch, xi[4 + c]);
          FL(compress)(b->uj[c] + k, touch, xj[4 + c]);
        }
    }
    b->n = k + added;
  }
  FL_PAIRS_FLUSH(m, b, a, rot, hist_on, dt_hist, sink, st, owned);
  FL(note_maxima)(st, v_eq2, max_ov);
  if (owned && block_cost)
    tally_end(&tally, block_cost);
  return q1 - q0 - skipped; /* the pairs whose rows were read */
}

/* FL_PAIRS_BODY, specialised on spin and tangential history, for one
 * thread's pairs (list NULL) or an owner list. */
FL_TARGET static size_t FL_PAIRS(const sd_dem_model *m, sd_dem_arrays *a, const double *P,
                                 const uint64_t *list, size_t q0, size_t q1, double dt_hist,
                                 int rot, contact_block *b, pair_sink *sink, step_stats *st,
                                 double *block_cost) {
  const int hist_on = a->hx != NULL;
#define SD_DEM_PAIRS(R, H, O)                                                                      \
  FL_PAIRS_BODY(m, a, P, list, q0, q1, dt_hist, b, sink, st, block_cost, R, H, O)
#define SD_DEM_PAIRS_OF(O)                                                                         \
  do {                                                                                             \
    if (rot && hist_on)                                                                            \
      return SD_DEM_PAIRS(1, 1, O);                                                                \
    if (rot)                                                                                       \
      return SD_DEM_PAIRS(1, 0, O);                                                                \
    if (hist_on)                                                                                   \
      return SD_DEM_PAIRS(0, 1, O);                                                                \
    return SD_DEM_PAIRS(0, 0, O);                                                                  \
  } while (0)
  if (list)
    SD_DEM_PAIRS_OF(1);
  SD_DEM_PAIRS_OF(0);
#undef SD_DEM_PAIRS_OF
#undef SD_DEM_PAIRS
}

/* the parameters are the next inclusion's to define */
#undef FL_LANES
#undef FL_PAIRS_BODY
#undef FL_PAIRS
#undef FL_TARGET
#undef FL_V
#undef FL_ROW
#undef FL_DIRECT_MIN
#undef FL
#undef FL_CMP
#undef FL_PAIRS_FLUSH
