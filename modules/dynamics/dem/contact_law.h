/* The contact law of one Hertz contact: normal force with its damping, the
 * tangential spring with its slip and Coulomb's cap, the torques, the energy
 * and the two figures the step control reads. One source for every form of
 * the kernel: dem_system.c includes this file once with a double per
 * contact (the block kernel's loop, which the compiler vectorises) and once
 * per instruction set with a vector of lanes (the pair loop's groups that
 * touch in every lane), after it has defined
 *   CL_LAW        the name of the function,
 *   CL_TARGET     its target attribute (empty for the double),
 *   CL_T          the type of a value, CL_MASK the type of a test's result,
 *   CL_ADD, CL_SUB, CL_MUL, CL_DIV, CL_SQRT, CL_NEG (IEEE operations),
 *   CL_C(x)       the constant x as a CL_T,
 *   CL_LT, CL_GT  tests, CL_AND (both), CL_IF(flag, mask) (mask when the
 *                 int flag is set, else none), CL_SEL(mask, yes, no),
 *   CL_ANY(mask)  whether a lane may be in the mask: the lanes skip the
 *                 rescaling of the spring and the sliding (two square
 *                 roots and three divisions) when none is in either (a
 *                 vector's test; 1 for the double, whose loop has no
 *                 branches: the compiler vectorises it).
 * Each value is computed by the same operations in the same order in every
 * form (C11 allows no contraction into fused multiply-adds), so every lane
 * of every form has the bits of the double: what keeps the results of a run
 * independent of the instruction set (tests/validation/dynamics_simd). It
 * undefines the parameters at its end.
 *
 * in[CL_IN_*], out[CL_OUT_*]: the slots of contact_law_slots below. */
#ifndef SD_DEM_CONTACT_LAW_SLOTS
#define SD_DEM_CONTACT_LAW_SLOTS
/* the inputs: the separation j - i and its square, the radii, the pair's
 * constants (sd_dem_pair_consts), the predicted relative velocity v_i - v_j
 * and spins, the same at the half step (the slip) and the tangential spring */
enum {
  CL_IN_DX,
  CL_IN_DY,
  CL_IN_DZ,
  CL_IN_D2,
  CL_IN_RI,
  CL_IN_RJ,
  CL_IN_KN,
  CL_IN_CN,
  CL_IN_KT,
  CL_IN_CT,
  CL_IN_MU,
  CL_IN_MS,
  CL_IN_V,
  CL_IN_WI = CL_IN_V + 3,
  CL_IN_WJ = CL_IN_WI + 3,
  CL_IN_U = CL_IN_WJ + 3,
  CL_IN_UI = CL_IN_U + 3,
  CL_IN_UJ = CL_IN_UI + 3,
  CL_IN_H = CL_IN_UJ + 3,
  CL_IN_COUNT = CL_IN_H + 3
};
/* the outputs: the force on i, the torques on i and j, the energy, v_eq^2,
 * the overlap over the smaller radius and the spring after the step */
enum {
  CL_OUT_F,
  CL_OUT_TI = CL_OUT_F + 3,
  CL_OUT_TJ = CL_OUT_TI + 3,
  CL_OUT_E = CL_OUT_TJ + 3,
  CL_OUT_VEQ2,
  CL_OUT_OV,
  CL_OUT_H,
  CL_OUT_COUNT = CL_OUT_H + 3
};
#endif

/* (li w_i + lj w_j) x n added to v: the spins' share of the contact
 * point's relative velocity (w: the spins of i, then of j) */
#define CL_LEVER(v, w, li, lj, nx, ny, nz)                                                         \
  do {                                                                                             \
    CL_T wx_ = CL_ADD(CL_MUL(li, (w)[0]), CL_MUL(lj, (w)[3]));                                     \
    CL_T wy_ = CL_ADD(CL_MUL(li, (w)[1]), CL_MUL(lj, (w)[4]));                                     \
    CL_T wz_ = CL_ADD(CL_MUL(li, (w)[2]), CL_MUL(lj, (w)[5]));                                     \
    (v)[0] = CL_ADD((v)[0], CL_SUB(CL_MUL(wy_, nz), CL_MUL(wz_, ny)));                             \
    (v)[1] = CL_ADD((v)[1], CL_SUB(CL_MUL(wz_, nx), CL_MUL(wx_, nz)));                             \
    (v)[2] = CL_ADD((v)[2], CL_SUB(CL_MUL(wx_, ny), CL_MUL(wy_, nx)));                             \
  } while (0)

CL_TARGET static inline __attribute__((always_inline)) void
CL_LAW(const CL_T *restrict in, CL_T *restrict out, int clamp, int rot, int hist_on, CL_T dt_hist) {
  const CL_T zero = CL_C(0.0), one = CL_C(1.0);
  CL_T d = CL_SQRT(in[CL_IN_D2]), inv = CL_DIV(one, d);
  CL_T nx = CL_MUL(in[CL_IN_DX], inv), ny = CL_MUL(in[CL_IN_DY], inv),
       nz = CL_MUL(in[CL_IN_DZ], inv);
  CL_T ri = in[CL_IN_RI], rj = in[CL_IN_RJ];
  CL_T delta = CL_SUB(CL_ADD(ri, rj), d);
  CL_T half_delta = CL_MUL(CL_C(0.5), delta);
  CL_T li = CL_SUB(ri, half_delta), lj = CL_SUB(rj, half_delta);
  CL_T vr[3] = {in[CL_IN_V], in[CL_IN_V + 1], in[CL_IN_V + 2]};
  if (rot)
    CL_LEVER(vr, in + CL_IN_WI, li, lj, nx, ny, nz);
  CL_T vn = CL_ADD(CL_ADD(CL_MUL(vr[0], nx), CL_MUL(vr[1], ny)), CL_MUL(vr[2], nz));
  CL_T sd = CL_SQRT(delta), qd = CL_SQRT(sd);
  CL_T kn = in[CL_IN_KN];
  CL_T fn = CL_ADD(CL_MUL(CL_MUL(kn, delta), sd), CL_MUL(CL_MUL(in[CL_IN_CN], qd), vn));
  CL_T en = CL_MUL(CL_MUL(CL_MUL(CL_MUL(CL_C(0.4), kn), delta), delta), sd);
  CL_T ktt = CL_MUL(in[CL_IN_KT], sd), etat = CL_MUL(in[CL_IN_CT], qd);
  fn = CL_SEL(CL_IF(clamp, CL_LT(fn, zero)), zero, fn);
  CL_T nfn = CL_NEG(fn);
  CL_T fx = CL_MUL(nfn, nx), fy = CL_MUL(nfn, ny), fz = CL_MUL(nfn, nz);
  CL_T energy = en;
  if (hist_on) {
    CL_T vtx = CL_SUB(vr[0], CL_MUL(vn, nx)), vty = CL_SUB(vr[1], CL_MUL(vn, ny)),
         vtz = CL_SUB(vr[2], CL_MUL(vn, nz));
    CL_T hx = in[CL_IN_H], hy = in[CL_IN_H + 1], hz = in[CL_IN_H + 2];
    CL_T hn = CL_ADD(CL_ADD(CL_MUL(hx, nx), CL_MUL(hy, ny)), CL_MUL(hz, nz));
    CL_T h2 = CL_ADD(CL_ADD(CL_MUL(hx, hx), CL_MUL(hy, hy)), CL_MUL(hz, hz));
    hx = CL_SUB(hx, CL_MUL(hn, nx));
    hy = CL_SUB(hy, CL_MUL(hn, ny));
    hz = CL_SUB(hz, CL_MUL(hn, nz));
    CL_T p2 = CL_ADD(CL_ADD(CL_MUL(hx, hx), CL_MUL(hy, hy)), CL_MUL(hz, hz));
    /* the length correction is 1 + hn^2 / (2 p2): skip it below rounding */
    CL_MASK rescale = CL_AND(CL_GT(p2, zero), CL_GT(CL_MUL(hn, hn), CL_MUL(CL_C(1e-15), p2)));
    if (CL_ANY(rescale)) {
      CL_T s = CL_SQRT(CL_DIV(h2, CL_SEL(rescale, p2, one)));
      s = CL_SEL(rescale, s, one);
      hx = CL_MUL(hx, s);
      hy = CL_MUL(hy, s);
      hz = CL_MUL(hz, s);
    }
    CL_T u[3] = {in[CL_IN_U], in[CL_IN_U + 1], in[CL_IN_U + 2]};
    if (rot)
      CL_LEVER(u, in + CL_IN_UI, li, lj, nx, ny, nz);
    CL_T slx = CL_MUL(u[0], dt_hist), sly = CL_MUL(u[1], dt_hist), slz = CL_MUL(u[2], dt_hist);
    CL_T sn = CL_ADD(CL_ADD(CL_MUL(slx, nx), CL_MUL(sly, ny)), CL_MUL(slz, nz));
    hx = CL_ADD(hx, CL_SUB(slx, CL_MUL(sn, nx)));
    hy = CL_ADD(hy, CL_SUB(sly, CL_MUL(sn, ny)));
    hz = CL_ADD(hz, CL_SUB(slz, CL_MUL(sn, nz)));
    CL_T nktt = CL_NEG(ktt);
    CL_T ftx = CL_SUB(CL_MUL(nktt, hx), CL_MUL(etat, vtx)),
         fty = CL_SUB(CL_MUL(nktt, hy), CL_MUL(etat, vty)),
         ftz = CL_SUB(CL_MUL(nktt, hz), CL_MUL(etat, vtz));
    CL_T ft2 = CL_ADD(CL_ADD(CL_MUL(ftx, ftx), CL_MUL(fty, fty)), CL_MUL(ftz, ftz));
    CL_T cap = CL_MUL(in[CL_IN_MU], fn);
    CL_MASK slide = CL_GT(ft2, CL_MUL(cap, cap));
    if (CL_ANY(slide)) {
      CL_T ratio = CL_DIV(cap, CL_SQRT(CL_SEL(slide, ft2, one)));
      ratio = CL_SEL(slide, ratio, one);
      ftx = CL_MUL(ftx, ratio);
      fty = CL_MUL(fty, ratio);
      ftz = CL_MUL(ftz, ratio);
      /* sliding: Coulomb, and the spring is shortened to match (LAMMPS'
       * history rescaling) */
      CL_MASK stiff = CL_GT(ktt, zero);
      CL_T ikt = CL_DIV(one, CL_SEL(stiff, ktt, one));
      CL_T shx = CL_SEL(stiff, CL_MUL(CL_NEG(CL_ADD(ftx, CL_MUL(etat, vtx))), ikt), zero);
      CL_T shy = CL_SEL(stiff, CL_MUL(CL_NEG(CL_ADD(fty, CL_MUL(etat, vty))), ikt), zero);
      CL_T shz = CL_SEL(stiff, CL_MUL(CL_NEG(CL_ADD(ftz, CL_MUL(etat, vtz))), ikt), zero);
      hx = CL_SEL(slide, shx, hx);
      hy = CL_SEL(slide, shy, hy);
      hz = CL_SEL(slide, shz, hz);
    }
    CL_T spring = CL_ADD(CL_ADD(CL_MUL(hx, hx), CL_MUL(hy, hy)), CL_MUL(hz, hz));
    energy = CL_ADD(energy, CL_MUL(CL_MUL(CL_C(0.5), ktt), spring));
    out[CL_OUT_H] = hx;
    out[CL_OUT_H + 1] = hy;
    out[CL_OUT_H + 2] = hz;
    fx = CL_ADD(fx, ftx);
    fy = CL_ADD(fy, fty);
    fz = CL_ADD(fz, ftz);
  }
  out[CL_OUT_F] = fx;
  out[CL_OUT_F + 1] = fy;
  out[CL_OUT_F + 2] = fz;
  if (rot) {
    /* the tangential part of f acts at the contact point */
    CL_T fnn = CL_ADD(CL_ADD(CL_MUL(fx, nx), CL_MUL(fy, ny)), CL_MUL(fz, nz));
    CL_T tx = CL_SUB(fx, CL_MUL(fnn, nx)), ty = CL_SUB(fy, CL_MUL(fnn, ny)),
         tz = CL_SUB(fz, CL_MUL(fnn, nz));
    CL_T qx = CL_SUB(CL_MUL(ny, tz), CL_MUL(nz, ty)), qy = CL_SUB(CL_MUL(nz, tx), CL_MUL(nx, tz)),
         qz = CL_SUB(CL_MUL(nx, ty), CL_MUL(ny, tx));
    out[CL_OUT_TI] = CL_MUL(li, qx);
    out[CL_OUT_TI + 1] = CL_MUL(li, qy);
    out[CL_OUT_TI + 2] = CL_MUL(li, qz);
    out[CL_OUT_TJ] = CL_MUL(lj, qx);
    out[CL_OUT_TJ + 1] = CL_MUL(lj, qy);
    out[CL_OUT_TJ + 2] = CL_MUL(lj, qz);
  }
  out[CL_OUT_E] = energy;
  out[CL_OUT_VEQ2] = CL_ADD(CL_MUL(vn, vn), CL_DIV(CL_MUL(CL_C(2.0), en), in[CL_IN_MS]));
  out[CL_OUT_OV] = CL_DIV(delta, CL_SEL(CL_LT(ri, rj), ri, rj));
}

/* the parameters are the next inclusion's to define */
#undef CL_LEVER
#undef CL_LAW
#undef CL_TARGET
#undef CL_T
#undef CL_MASK
#undef CL_ADD
#undef CL_SUB
#undef CL_MUL
#undef CL_DIV
#undef CL_SQRT
#undef CL_NEG
#undef CL_C
#undef CL_LT
#undef CL_GT
#undef CL_AND
#undef CL_IF
#undef CL_SEL
#undef CL_ANY
