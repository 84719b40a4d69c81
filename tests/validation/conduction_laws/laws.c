/* Conductance laws and the exposure height map against geometry and limits.
 * - liu2017 is pi k a^2 / d with a = sqrt(R* d), for any d (an identity);
 * - lens radius: equal spheres at overlap delta give a^2 = r delta - delta^2/4
 *   exactly, so for small overlaps a -> sqrt(2) x the Hertz sqrt(R* delta);
 *   a sphere inside another touches over the smaller radius; apart, 0;
 * - the gap conductance equals the integral it closes, int 2 pi rho k /
 *   (s + lambda + rho^2/(2R*)) drho to rho_max, by Simpson's rule (error
 *   O(h^4), 1e-10 here), falls with the gap and stays finite at contact;
 * - the gas bath of III-4.9 at a = 0 is 2 pi k r/(2 - pi/4), 0 at a = r;
 * - the plate laws are the r_j -> infinity limits of the pair laws;
 * - exposure: in a 3-layer lattice exactly the top layer is exposed; a small
 *   grain on a big one hides nothing of it but is itself exposed; a grain
 *   under an overhanging neighbour is hidden; periodic columns wrap. */
#include "conductance.h"
#include "exposure.h"
#include "sd_test.h"
#include "thermal.h"
#include <math.h>

static double gap_integral(double k, double r1, double r2, double s, double lambda) {
  double Rs = r1 * r2 / (r1 + r2), rho_max = fmin(r1, r2);
  int n = 20000;
  double h = rho_max / n, sum = 0.0;
  for (int i = 0; i <= n; i++) {
    double rho = i * h;
    double f = 2.0 * CC_PI * rho * k / (s + lambda + rho * rho / (2.0 * Rs));
    sum += f * (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
  }
  return sum * h / 3.0;
}

int main(void) {
  double r = 15e-6, k = 40.0;
  /* harmonic mean */
  CHECK_REL(cc_harmonic_conductivity(k, k), k, 1e-15);
  CHECK(cc_harmonic_conductivity(k, 0.0) == 0.0);
  CHECK_REL(cc_harmonic_conductivity(1.0, 3.0), 1.5, 1e-15);
  /* liu2017 identity */
  for (double d = 1e-9; d < 1e-5; d *= 3.7) {
    double Rs = r * 0.5 * r / (1.5 * r), a2 = Rs * d;
    CHECK_REL(cc_h_liu2017(k, r, 0.5 * r), CC_PI * k * a2 / d, 1e-14);
  }
  /* lens radius */
  for (double delta = 1e-10; delta < 1e-6; delta *= 10) {
    double a = cc_contact_radius_geometric(r, r, 2 * r - delta);
    CHECK_REL(a * a, r * delta - 0.25 * delta * delta, 1e-6);
    CHECK_REL(a / cc_contact_radius_hertz(r, r, 2 * r - delta), sqrt(2.0), 1e-3);
  }
  CHECK(cc_contact_radius_geometric(r, r, 2 * r + 1e-9) == 0.0);
  CHECK(cc_contact_radius_hertz(r, r, 2 * r + 1e-9) == 0.0);
  CHECK(cc_contact_radius_geometric(r, 0.1 * r, 0.5 * r) == 0.1 * r);
  CHECK_REL(cc_h_contact_radius(k, 2e-6), 2 * k * 2e-6, 1e-15);
  CHECK_REL(cc_h_neck_thesis(k, 5e-6, 2 * r), CC_PI * k * 25e-12 / (2 * r), 1e-15);
  {
    /* full coalescence: the centres meet (d_12 -> 0) and the thesis's
     * pi k a^2 / d_12 diverges; the path is floored at the neck radius a, so
     * H is pi k a there, continuous at d_12 = a and the thesis's above it */
    double neck = cbrt(2.0) * r; /* Pokluda's end state */
    CHECK_REL(cc_h_neck_thesis(k, neck, 0.0), CC_PI * k * neck, 1e-15);
    CHECK_REL(cc_h_neck_thesis(k, neck, 1.0842e-19), CC_PI * k * neck, 1e-15);
    CHECK_REL(cc_h_neck_thesis(k, neck, neck), CC_PI * k * neck, 1e-15);
    CHECK_REL(cc_h_neck_thesis(k, neck, 1.5 * neck), CC_PI * k * neck / 1.5, 1e-15);
    /* Pokluda geometry, d_12 = 2 a cos(theta) with the neck a sin(theta):
     * the floor binds from tan(theta) = 2, theta = 63.4 degrees, only */
    double a0 = r;
    for (double deg = 5.0; deg < 90.0; deg += 5.0) {
      double th = deg * CC_PI / 180.0;
      double a = a0 * cbrt(4.0 / ((1.0 + cos(th)) * (1.0 + cos(th)) * (2.0 - cos(th))));
      double x = a * sin(th), d12 = 2.0 * a * cos(th);
      double thesis = CC_PI * k * x * x / d12;
      if (deg < 63.4)
        CHECK_REL(cc_h_neck_thesis(k, x, d12), thesis, 1e-15);
      else
        CHECK(cc_h_neck_thesis(k, x, d12) < thesis && isfinite(cc_h_neck_thesis(k, x, d12)));
    }
  }
  /* gap conductance: the closed form equals its integral */
  double kg = 0.026, lam = 6.8e-8;
  double prev = INFINITY;
  for (double s = 0.0; s < 2e-5; s += 2.5e-6) {
    double h = cc_h_gas_gap(kg, r, 0.1 * r, s, lam);
    double q = gap_integral(kg, r, 0.1 * r, s, lam);
    CHECK_REL(h, q, 1e-9);
    CHECK(h < prev && isfinite(h));
    prev = h;
  }
  printf("gap conductance: touching %.6e W/K (integral %.6e), 10 um %.6e W/K\n",
         cc_h_gas_gap(kg, r, r, 0.0, lam), gap_integral(kg, r, r, 0.0, lam),
         cc_h_gas_gap(kg, r, r, 1e-5, lam));
  CHECK(cc_h_gas_gap(kg, r, r, 0.0, 0.0) == 0.0); /* refused: the integral diverges */
  /* gas bath */
  CHECK_REL(cc_h_gas_bath(kg, r, 0.0), kg * 2 * CC_PI * r / (2 - 0.25 * CC_PI), 1e-15);
  CHECK(cc_h_gas_bath(kg, r, r) == 0.0);
  CHECK(cc_h_gas_bath(kg, r, 2 * r) == 0.0);
  /* plate limits */
  CHECK_REL(cc_h_liu2017(k, r, 1e9), cc_h_plate_liu2017(k, r), 1e-12);
  double delta = 1e-7;
  CHECK_REL(cc_contact_radius_geometric(r, 1e3, r + 1e3 - delta),
            cc_plate_contact_radius_geometric(r, delta), 1e-6);
  CHECK_REL(cc_contact_radius_hertz(r, 1e3, r + 1e3 - delta),
            cc_plate_contact_radius_hertz(r, delta), 1e-6);

  /* exposure: 4 x 4 x 3 lattice */
  enum { NX = 4, NP = NX * NX * 3 };
  double x[NP + 3], y[NP + 3], z[NP + 3], rr[NP + 3];
  int32_t ex[NP + 3];
  int n = 0;
  for (int c = 0; c < 3; c++)
    for (int b = 0; b < NX; b++)
      for (int a = 0; a < NX; a++, n++) {
        x[n] = r + 2 * r * a;
        y[n] = r + 2 * r * b;
        z[n] = r + 2 * r * c;
        rr[n] = r;
      }
  cc_height_map map = {{0, 0}, {0, 0}, 0, 0, {0, 0}, NULL, 0};
  double lo[2] = {0, 0}, hi[2] = {2 * r * NX, 2 * r * NX};
  int walls[2] = {0, 0}, periodic[2] = {1, 1};
  CHECK(cc_exposure(&map, lo, hi, walls, 0.5 * r, (size_t)n, x, y, z, rr, ex) == 0);
  int wrong = 0;
  for (int i = 0; i < n; i++)
    wrong += ex[i] != (i >= 2 * NX * NX);
  CHECK(wrong == 0);
  /* a small grain resting on a top grain: both exposed */
  x[n] = x[NP - 1];
  y[n] = y[NP - 1];
  z[n] = z[NP - 1] + r + 0.1 * r;
  rr[n] = 0.1 * r;
  CHECK(cc_exposure(&map, lo, hi, walls, 0.5 * r, (size_t)n + 1, x, y, z, rr, ex) == 0);
  CHECK(ex[n] == 1 && ex[NP - 1] == 1);
  /* a small grain tucked under a big one that overhangs it: hidden */
  x[n] = x[NP - 1] + 0.2 * r;
  z[n] = z[NP - 1] - r - 0.2 * r; /* below the top grain's centre column, inside the layer gap */
  CHECK(cc_exposure(&map, lo, hi, walls, 0.25 * r, (size_t)n + 1, x, y, z, rr, ex) == 0);
  CHECK(ex[n] == 0);
  /* periodic: a lid of radius 3r centred on x = 0 above the bed covers, through the wrap,
   * the top grain at x = L - r (its footprint [L - 2r, L] lies inside the lid's disk, whose
   * half-width at 2r from the centre is sqrt(5) r > r): hidden with periodic columns,
   * exposed with walls, where the lid's disk stops at x = 0 */
  x[n] = 0.0;
  y[n] = y[0];
  z[n] = z[NP - 1] + 5 * r;
  rr[n] = 3 * r;
  int under = 2 * NX * NX + (NX - 1); /* top layer, x = L - r, row y[0] */
  CHECK(cc_exposure(&map, lo, hi, periodic, 0.5 * r, (size_t)n + 1, x, y, z, rr, ex) == 0);
  int32_t with_wrap = ex[under], lid = ex[n];
  CHECK(cc_exposure(&map, lo, hi, walls, 0.5 * r, (size_t)n + 1, x, y, z, rr, ex) == 0);
  printf(
      "lid across x = 0: exposed %d; grain under its periodic image: %d (periodic), %d (walls)\n",
      lid, with_wrap, ex[under]);
  CHECK(lid == 1 && with_wrap == 0 && ex[under] == 1);
  cc_height_map_free(&map);
  return sd_test_finish("conduction_laws");
}
