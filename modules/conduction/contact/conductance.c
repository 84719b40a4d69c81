/* Conductance laws (see conductance.h). */
#include "conductance.h"
#include "thermal.h"

#include <math.h>

double cc_harmonic_conductivity(double k_i, double k_j) {
  double s = k_i + k_j;
  return s > 0.0 ? 2.0 * k_i * k_j / s : 0.0;
}

double cc_h_liu2017(double k_c, double r_i, double r_j) {
  return CC_PI * k_c * r_i * r_j / (r_i + r_j);
}

double cc_contact_radius_geometric(double r_i, double r_j, double d) {
  if (d >= r_i + r_j)
    return 0.0;
  double small = r_i < r_j ? r_i : r_j;
  if (d <= fabs(r_i - r_j))
    return small;
  double x = (d * d + r_i * r_i - r_j * r_j) / (2.0 * d); /* centre i to the contact plane */
  double a2 = r_i * r_i - x * x;
  return a2 > 0.0 ? fmin(sqrt(a2), small) : 0.0;
}

double cc_contact_radius_hertz(double r_i, double r_j, double d) {
  double delta = r_i + r_j - d;
  if (delta <= 0.0)
    return 0.0;
  return sqrt(r_i * r_j / (r_i + r_j) * delta);
}

double cc_h_contact_radius(double k_c, double a) { return 2.0 * k_c * (a > 0.0 ? a : 0.0); }

double cc_h_neck_thesis(double k_c, double r_neck, double d12) {
  if (r_neck <= 0.0 || d12 < 0.0)
    return 0.0;
  /* the centres meet at full coalescence (d_12 -> 0): the path is taken no
   * shorter than the neck is wide (conductance.h) */
  return CC_PI * k_c * r_neck * r_neck / fmax(d12, r_neck);
}

double cc_h_gas_bath(double k_gas, double r, double a) {
  if (a < 0.0)
    a = 0.0;
  if (a > r)
    a = r;
  double q = a / r;
  return k_gas * 2.0 * CC_PI * (1.0 - 0.5 * q * q) * (r - a) / (2.0 - 0.25 * CC_PI);
}

double cc_h_gas_gap(double k_gas, double r_i, double r_j, double gap, double lambda) {
  double rstar = r_i * r_j / (r_i + r_j);
  double rho = r_i < r_j ? r_i : r_j;
  double s = (gap > 0.0 ? gap : 0.0) + lambda;
  if (s <= 0.0)
    return 0.0; /* no mean free path and touching: the integral diverges; refuse */
  return 2.0 * CC_PI * k_gas * rstar * log1p(rho * rho / (2.0 * rstar * s));
}

double cc_h_plate_liu2017(double k_c, double r) { return CC_PI * k_c * r; }

double cc_plate_contact_radius_geometric(double r, double delta) {
  if (delta <= 0.0)
    return 0.0;
  if (delta >= r)
    return r;
  return sqrt(r * r - (r - delta) * (r - delta));
}

double cc_plate_contact_radius_hertz(double r, double delta) {
  return delta > 0.0 ? sqrt(r * delta) : 0.0;
}
