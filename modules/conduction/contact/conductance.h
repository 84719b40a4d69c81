/* Conductance laws between particles and with the gas [W/K], all >= 0.
 * The flux into particle i from j is H_ij (T_j - T_i). Pure functions. */
#ifndef CC_CONDUCTANCE_H
#define CC_CONDUCTANCE_H

/* k_c = 2 k_i k_j / (k_i + k_j), the harmonic mean (III-4.2); 0 if both are 0. */
double cc_harmonic_conductivity(double k_i, double k_j);

/* liu2017 (III-4.7 with the sign fixed): H = pi k_c a^2 / d with the Hertz
 * radius a = sqrt(R* d), i.e. H = pi k_c r_i r_j / (r_i + r_j). */
double cc_h_liu2017(double k_c, double r_i, double r_j);

/* Radius of the circle where two spheres at centre distance d intersect
 * (lens geometry); 0 when apart, the smaller radius when one is inside. */
double cc_contact_radius_geometric(double r_i, double r_j, double d);
/* Hertz contact radius from the overlap delta = r_i + r_j - d: sqrt(R* delta). */
double cc_contact_radius_hertz(double r_i, double r_j, double d);

/* contact_radius (Batchelor-O'Brien, Vargas-McCarthy): H = 2 k_c a. */
double cc_h_contact_radius(double k_c, double a);

/* Sintered neck (III-5.93): H = pi k_c r_neck^2 / max(d_12, r_neck), d_12 the
 * centre distance. The thesis divides by d_12 alone, which diverges as the
 * sintering approach brings the centres together (d_12 = 2 a cos(theta) -> 0
 * at full coalescence): two merged grains are one body, and a conductance of
 * ~1e12 W/K between them stalled the implicit solve (a residual that no
 * smaller step reduced). The floor binds only once d_12 < r_neck (theta above
 * ~60 degrees for equal spheres), where the pair is nearly one sphere; it
 * caps H at pi k_c r_neck, of the order of the constriction conductance
 * 2 k_c r_neck of the same neck. */
double cc_h_neck_thesis(double k_c, double r_neck, double d12);

/* Gas exchange of one particle with the interstitial gas at T_gas (III-4.9,
 * sign fixed): H_e = k_gas 2 pi [1 - (a/r)^2 / 2] (r - a) / (2 - pi/4), with a
 * the particle's contact radius (clamped to [0, r]). */
double cc_h_gas_bath(double k_gas, double r, double a);

/* Particle-gas-particle gap conductance: the gas lens between two spheres at
 * surface gap s (s <= 0 counts as touching), the gap profile approximated by
 * s + rho^2 / (2 R*), integrated out to rho_max = min(r_i, r_j):
 *   H = 2 pi k_gas R* ln(1 + rho_max^2 / (2 R* (s + lambda))),
 * where lambda (the gas mean free path, Smoluchowski) keeps the touching
 * limit finite. */
double cc_h_gas_gap(double k_gas, double r_i, double r_j, double gap, double lambda);

/* A sphere on a plane at overlap delta (>= 0): the limits r_j -> infinity of
 * the two laws. liu2017: pi k_c r; contact_radius: 2 k_c a with the geometric
 * radius sqrt(r^2 - (r - delta)^2) or the Hertz one sqrt(r delta). */
double cc_h_plate_liu2017(double k_c, double r);
double cc_plate_contact_radius_geometric(double r, double delta);
double cc_plate_contact_radius_hertz(double r, double delta);

#endif
