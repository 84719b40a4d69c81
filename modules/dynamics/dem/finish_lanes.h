/* The finishing pass over FL_LANES rows at a time: one body for every vector
 * width. dem_system.c includes this file once per instruction set, after it
 * has defined
 *   FL_BODY    the function's name, FL_TARGET its target attribute;
 *   FL_V       the vector of FL_LANES doubles, and FL(name) the width's
 *              primitives (set1, zero, add, sub, mul, div, sqrt, loadu,
 *              storeu, blend, maskstore, nonfinite, flags, forces,
 *              store_rows; FL_CMP(a, b, predicate): bits of the lanes where
 *              it holds);
 * masks are bits (bit k: lane k) for every width. It undefines them at its end.
 *
 * finish_rows for the rows [i0, i0 + FL_LANES) (in free flight, frozen or
 * neither), all of the memo's inertia, in one rate, without a blade: the
 * same operations in the same order as kick_drift and particle_prepare on
 * each row (no contraction), in vectors, so the same bits. The sums are
 * added row by row in order. A row that leaves a periodic side is wrapped
 * by the scalar expression; the Hertz walls of a row on them are taken in
 * lanes with row_prepare's operations, its notes of them in lane order by
 * lanes_finish; a row in free flight that met a wall (or any row of the
 * linear law on one) is prepared by the scalar code (particle_prepare).
 * Why: the scalar pass took about 480
 * instructions per row-step in a landing bed, and it was bound by their
 * count (module README, "Particle passes"). */
FL_TARGET static inline __attribute__((always_inline)) void
FL_BODY(const sd_dem_model *m, sd_dem_arrays *a, size_t i0, double *P, double *F, double half_prev,
        double h, double dt, int rot, int energies, double g_norm, row_inertia *memo,
        pass_sums *sum, chunk_sums *out, const int frozen_lanes) {
  const row_inertia *in = memo;
  step_stats *pre = &out->pre;
  const unsigned all = (1u << FL_LANES) - 1u;
  const FL_V mi = FL(set1)(in->m), im = FL(set1)(in->im), ii = FL(set1)(in->ii), zero = FL(zero)();
  /* rows in free flight: force m g, no torque, stored at their first step
   * (mark 1, then 2), spin kept, no packed row (finish_rows); frozen rows
   * (not in free flight): force stored, motion zero, position kept, only
   * their potential energy summed */
  unsigned flying, first, still;
  FL(flags)(a, i0, frozen_lanes, &flying, &first, &still);
  FL_V fr[6]; /* fr[c]: component c of the new forces and torques */
  FL(forces)(F, i0, fr);
  for (int c = 0; c < 3; c++) {
    fr[c] = FL(blend)(flying, fr[c], FL(mul)(mi, FL(set1)(m->gravity[c])));
    fr[3 + c] = FL(blend)(flying, fr[3 + c], zero);
  }
  double *vel[3] = {a->vx + i0, a->vy + i0, a->vz + i0};
  double *pos[3] = {a->x + i0, a->y + i0, a->z + i0};
  double *frc[3] = {a->fx + i0, a->fy + i0, a->fz + i0};
  lanes8 L;
  const unsigned store = (~flying | first) & all;
  for (int c = 0; c < 3; c++)
    FL(maskstore)(frc[c], store, fr[c]);
  if (rot) {
    FL(maskstore)(a->tx + i0, store, fr[3]);
    FL(maskstore)(a->ty + i0, store, fr[4]);
    FL(maskstore)(a->tz + i0, store, fr[5]);
  }
  if (g_norm > 0.0 && !a->no_balance) {
    FL_V f2 = FL(add)(FL(add)(FL(mul)(fr[0], fr[0]), FL(mul)(fr[1], fr[1])), FL(mul)(fr[2], fr[2]));
    FL_V q = FL(div)(FL(mul)(FL(sqrt)(f2), im), FL(set1)(g_norm));
    FL_V one = FL(set1)(1.0);
    FL(storeu)(L.fratio, FL(blend)(FL_CMP(q, one, _CMP_LT_OQ), one, q));
  } else
    FL(storeu)(L.fratio, zero);
  const FL_V hp = FL(set1)(half_prev), hh = FL(set1)(h), dtv = FL(set1)(dt);
  FL_V v[3], p[3];
  for (int c = 0; c < 3; c++)
    v[c] = FL(add)(FL(loadu)(vel[c]), FL(mul)(FL(mul)(hp, fr[c]), im));
  FL_V v2 = FL(add)(FL(add)(FL(mul)(v[0], v[0]), FL(mul)(v[1], v[1])), FL(mul)(v[2], v[2]));
  FL(storeu)(L.ke, FL(mul)(FL(mul)(FL(set1)(0.5), mi), v2));
  FL(storeu)(L.v2, v2);
  for (int c = 0; c < 3; c++)
    p[c] = FL(loadu)(pos[c]);
  if (energies) {
    FL_V g = FL(add)(
        FL(add)(FL(mul)(FL(set1)(m->gravity[0]), p[0]), FL(mul)(FL(set1)(m->gravity[1]), p[1])),
        FL(mul)(FL(set1)(m->gravity[2]), p[2]));
    FL(storeu)(L.gpe, FL(mul)(FL(set1)(-in->m), g));
  } else
    FL(storeu)(L.gpe, zero);
  for (int c = 0; c < 3; c++) {
    v[c] = FL(add)(v[c], FL(mul)(FL(mul)(hh, fr[c]), im));
    if (frozen_lanes)
      v[c] = FL(blend)(still, v[c], zero);
    FL(storeu)(vel[c], v[c]);
  }
  FL(storeu)
  (L.drift2, FL(add)(FL(add)(FL(mul)(v[0], v[0]), FL(mul)(v[1], v[1])), FL(mul)(v[2], v[2])));
  unsigned wrap = 0;
  for (int c = 0; c < 3; c++) {
    const FL_V moved = FL(add)(p[c], FL(mul)(dtv, v[c]));
    p[c] = frozen_lanes ? FL(blend)(still, moved, p[c]) : moved;
    if (m->periodic[c])
      wrap |= FL_CMP(p[c], FL(set1)(m->lo[c]), _CMP_LT_OQ) |
              FL_CMP(p[c], FL(set1)(m->hi[c]), _CMP_GE_OQ);
    FL(storeu)(pos[c], p[c]);
  }
  L.bad = FL(nonfinite)(v2) | FL(nonfinite)(FL(add)(FL(add)(fr[0], fr[1]), fr[2]));
  FL_V r = FL(loadu)(a->r + i0);
  FL_V w[3] = {zero, zero, zero};
  if (rot) {
    double *spin[3] = {a->wx + i0, a->wy + i0, a->wz + i0};
    for (int c = 0; c < 3; c++) {
      const FL_V w0 = FL(loadu)(spin[c]);
      w[c] = FL(blend)(flying, FL(add)(w0, FL(mul)(FL(mul)(hp, fr[3 + c]), ii)), w0);
    }
    FL_V w2 = FL(add)(FL(add)(FL(mul)(w[0], w[0]), FL(mul)(w[1], w[1])), FL(mul)(w[2], w[2]));
    FL_V lever = FL(mul)(FL(mul)(FL(mul)(FL(mul)(FL(set1)(0.5), mi), FL(set1)(0.4)), r), r);
    FL(storeu)(L.ke_spin, FL(mul)(lever, w2));
    for (int c = 0; c < 3; c++) {
      w[c] = FL(add)(w[c], FL(mul)(FL(mul)(hh, fr[3 + c]), ii));
      if (frozen_lanes)
        w[c] = FL(blend)(still, w[c], zero);
      FL(maskstore)(spin[c], ~flying & all, w[c]);
    }
  } else
    FL(storeu)(L.ke_spin, zero);
  L.still = still;
  lanes_sums(sum, &L, FL_LANES, frozen_lanes, energies);
  /* the next step's rows (particle_prepare, row_prepare); a row off a
   * periodic side is wrapped by the scalar code first */
  lanes_wrap(m, pos, wrap, FL_LANES);
  if (wrap)
    for (int c = 0; c < 3; c++)
      p[c] = FL(loadu)(pos[c]);
  FL_V vp[6];
  for (int c = 0; c < 3; c++) {
    vp[c] = FL(add)(v[c], FL(mul)(FL(mul)(hh, fr[c]), im));
    vp[3 + c] = rot ? FL(add)(w[c], FL(mul)(FL(mul)(hh, fr[3 + c]), ii)) : zero;
  }
  /* walls: the rows that touch one are taken below; the others' approach
   * is noted where it can count (a superset of the rows note_wall_approach
   * keeps: approach_v only grows) */
  unsigned touch = 0;
  FL_V overlap[3][2]; /* of the walls there are, for the walls' forces below */
  for (int ax = 0; ax < 3; ax++) {
    L.note[ax][0] = L.note[ax][1] = 0;
    if (!m->wall[ax])
      continue;
    FL_V gap[2] = {FL(sub)(r, FL(sub)(p[ax], FL(set1)(m->lo[ax]))),
                   FL(sub)(r, FL(sub)(FL(set1)(m->hi[ax]), p[ax]))};
    FL(storeu)(L.speed[ax], vp[ax]);
    for (int side = 0; side < 2; side++) {
      FL_V delta = gap[side];
      overlap[ax][side] = delta;
      FL(storeu)(L.overlap[ax][side], delta);
      FL_V towards = side == 0 ? FL(sub)(zero, vp[ax]) : vp[ax];
      touch |= FL_CMP(delta, zero, _CMP_GT_OQ);
      unsigned closing = FL_CMP(towards, zero, _CMP_GT_OQ);
      unsigned faster = FL_CMP(towards, FL(set1)(pre->approach_v), _CMP_GT_OQ);
      FL_V reach = FL(mul)(FL(mul)(FL(set1)(pre->horizon), towards), FL(set1)(1.0 + 1e-9));
      unsigned far = FL_CMP(FL(sub)(zero, delta), reach, _CMP_GT_OQ);
      L.note[ax][side] = closing & (faster | (~far & all));
    }
  }
  /* the packed rows: position, radius, half-step spin and vx; predicted
   * velocity and spin, half-step vy, vz (as row_prepare) */
  FL_V t0[8] = {p[0], p[1], p[2], r, w[0], w[1], w[2], v[0]};
  FL_V t1[8] = {vp[0], vp[1], vp[2], vp[3], vp[4], vp[5], v[1], v[2]};
  /* the force rows: gravity, and the walls of a row on them (Hertz) as
   * row_prepare computes them, in lanes; a row in free flight that met a
   * wall is prepared by the scalar code (lanes_finish) */
  FL_V tf[6] = {FL(mul)(mi, FL(set1)(m->gravity[0])),
                FL(mul)(mi, FL(set1)(m->gravity[1])),
                FL(mul)(mi, FL(set1)(m->gravity[2])),
                zero,
                zero,
                zero};
  unsigned walled = 0;
  if (touch && m->law == SD_DEM_HERTZ) {
    walled = touch & ~flying;
    touch &= flying;
  }
  if (walled) {
    const sd_dem_coef *c = &m->wall_coef[a->mat[i0]];
    contact_consts k;
    contact_consts_set(m, c, in->r, in->m, &k);
    const int friction = m->tangential && c->mu > 0.0;
    for (int ax = 0; ax < 3; ax++) {
      if (!m->wall[ax])
        continue;
      for (int side = 0; side < 2; side++) {
        const FL_V delta = overlap[ax][side];
        /* lanes_finish reads wall_e only in these lanes */
        const unsigned on = walled & FL_CMP(delta, zero, _CMP_GT_OQ);
        if (!on)
          continue;
        FL_V nv[3] = {zero, zero, zero}; /* from the particle towards the wall */
        nv[ax] = FL(set1)(side == 0 ? -1.0 : 1.0);
        FL_V vr[3] = {vp[0], vp[1], vp[2]};
        const FL_V li = FL(sub)(r, delta);
        if (m->rotation) { /* cross(li w, n) */
          const FL_V w[3] = {FL(mul)(li, vp[3]), FL(mul)(li, vp[4]), FL(mul)(li, vp[5])};
          vr[0] = FL(add)(vr[0], FL(sub)(FL(mul)(w[1], nv[2]), FL(mul)(w[2], nv[1])));
          vr[1] = FL(add)(vr[1], FL(sub)(FL(mul)(w[2], nv[0]), FL(mul)(w[0], nv[2])));
          vr[2] = FL(add)(vr[2], FL(sub)(FL(mul)(w[0], nv[1]), FL(mul)(w[1], nv[0])));
        }
        /* contact_force without history */
        const FL_V vn =
            FL(add)(FL(add)(FL(mul)(vr[0], nv[0]), FL(mul)(vr[1], nv[1])), FL(mul)(vr[2], nv[2]));
        const FL_V sd = FL(sqrt)(delta), qd = FL(sqrt)(sd);
        FL_V fn = FL(add)(FL(mul)(FL(mul)(FL(set1)(k.kn), delta), sd),
                          FL(mul)(FL(mul)(FL(set1)(k.cn), qd), vn));
        const FL_V en = FL(mul)(FL(mul)(FL(mul)(FL(set1)(0.4 * k.kn), delta), delta), sd);
        if (m->clamp)
          fn = FL(blend)(FL_CMP(fn, zero, _CMP_LT_OQ), fn, zero);
        FL_V fw[3];
        for (int q = 0; q < 3; q++)
          fw[q] = FL(mul)(FL(flip)(fn), nv[q]);
        if (friction) {
          FL_V vt[3];
          for (int q = 0; q < 3; q++)
            vt[q] = FL(sub)(vr[q], FL(mul)(vn, nv[q]));
          const FL_V vtm = FL(sqrt)(FL(add)(FL(add)(FL(mul)(vt[0], vt[0]), FL(mul)(vt[1], vt[1])),
                                            FL(mul)(vt[2], vt[2])));
          const unsigned slide = on & FL_CMP(vtm, zero, _CMP_GT_OQ);
          if (slide) {
            const FL_V kt = FL(mul)(FL(set1)(8.0 * c->g_star), FL(sqrt)(FL(mul)(r, delta)));
            const FL_V etat = FL(mul)(FL(set1)(fmax(c->alpha, 0.5)), FL(sqrt)(FL(mul)(mi, kt)));
            /* fmin(viscous, mu fn): the second where it is smaller or the first is NaN */
            const FL_V visc = FL(mul)(etat, vtm), cap = FL(mul)(FL(set1)(c->mu), fn);
            const FL_V ftm = FL(blend)(
                FL_CMP(cap, visc, _CMP_LT_OQ) | FL_CMP(visc, visc, _CMP_UNORD_Q), visc, cap);
            FL_V ft[3];
            for (int q = 0; q < 3; q++)
              ft[q] = FL(div)(FL(mul)(FL(flip)(ftm), vt[q]), vtm);
            const FL_V tq[3] = {FL(sub)(FL(mul)(nv[1], ft[2]), FL(mul)(nv[2], ft[1])),
                                FL(sub)(FL(mul)(nv[2], ft[0]), FL(mul)(nv[0], ft[2])),
                                FL(sub)(FL(mul)(nv[0], ft[1]), FL(mul)(nv[1], ft[0]))};
            for (int q = 0; q < 3; q++) {
              fw[q] = FL(blend)(slide, fw[q], FL(add)(fw[q], ft[q]));
              tf[3 + q] = FL(blend)(slide, tf[3 + q], FL(add)(tf[3 + q], FL(mul)(li, tq[q])));
            }
          }
        }
        for (int q = 0; q < 3; q++)
          tf[q] = FL(blend)(on, tf[q], FL(add)(tf[q], fw[q]));
        FL(storeu)(L.wall_e[ax][side], en);
      }
    }
  }
  FL(store_rows)(P, F, i0, flying, t0, t1, tf);
  L.flying = flying;
  L.first = first;
  L.touch = touch;
  L.walled = walled;
  lanes_finish(m, a, i0, FL_LANES, &L, h, rot, P, F, memo, out);
}

/* the parameters are the next inclusion's to define */
#undef FL_LANES
#undef FL_BODY
#undef FL_TARGET
#undef FL_V
#undef FL
#undef FL_CMP
