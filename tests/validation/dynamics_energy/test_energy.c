/* Without damping and friction, velocity Verlet conserves the total energy
 * (kinetic + Hertz elastic, 2/5 k delta^(5/2) per contact) of a granular gas
 * in a periodic box: 125 spheres, 1e5 steps, many collisions.
 *
 * Tolerance. Velocity Verlet is symplectic: the energy error does not drift
 * but oscillates with the contacts, |dE| ~ (w dt)^2 / 8 x (energy held in
 * contacts), w ~ pi / t_c. With dt = t_c(v_max) / 400 that is
 * ~8e-6 x E_contact, and E_contact / E_total is a few per cent in a gas at
 * packing fraction 0.35, so |dE| / E ~ 2e-7 < 1e-6. A drift (a non-symplectic
 * step, a force that is not the gradient of the energy, a contact missed by
 * the neighbour list) would grow without bound over the 1e5 steps. */
#include "../dynamics_common/dem_harness.h"
#include "sd_test.h"
#include <math.h>

int main(void) {
  const double r = 25e-6;
  const int side = 5;                                 /* 5^3 = 125 particles */
  double a = 2.0 * r * pow(0.5236 / 0.35, 1.0 / 3.0); /* lattice spacing for phi = 0.35 */
  double lo[3] = {0, 0, 0}, hi[3] = {side * a, side * a, side * a};
  slsdem_boundary b[3] = {SLSDEM_BOUNDARY_PERIODIC, SLSDEM_BOUNDARY_PERIODIC,
                          SLSDEM_BOUNDARY_PERIODIC};
  dem_world w;
  world_init(&w, lo, hi, b, 0.0, SD_DEM_HERTZ, 0, 0, 0);
  w.mat[0].restitution = 1.0; /* alpha = 0: no damping */
  CHECK(world_prepare(&w) == 0);
  CHECK(w.model.coef[0].alpha == 0.0);
  double vmax;
  gas_fill(&w, r, side, a, 0, 0.0, 0.2, &vmax);
  size_t n = w.p.set.n;
  double ms = 0.5 * sd_dem_mass(&w.model, r, 0);
  double k = sd_dem_hertz_stiffness(w.model.coef[0].e_star, 0.5 * r);
  double dt = sd_dem_hertz_contact_time(ms, k, 2.0 * vmax) / 400.0;
  double e0 = 0.0, worst = 0.0, contact_frac = 0.0;
  long contacts = 0;
  for (long s = 0; s < 100000; s++) {
    sd_dem_report rep;
    if (world_step(&w, dt, 1, &rep) != 0) {
      CHECK(0);
      break;
    }
    double e = rep.kinetic + rep.elastic;
    if (s == 0)
      e0 = e;
    worst = fmax(worst, fabs(e - e0) / e0);
    contact_frac = fmax(contact_frac, rep.elastic / e);
    if (s % 100 == 0) /* count pairs in contact, as a sign that collisions happen */
      contacts += (long)rep.contacts;
  }
  printf("energy: %zu particles, 1e5 steps at dt = %.3e s, worst |dE|/E = %.3e, largest "
         "contact share %.3f, contacts seen %ld, neighbour builds %lld\n",
         n, dt, worst, contact_frac, contacts, (long long)w.nb.builds);
  CHECK(worst < 1e-6);
  CHECK(contacts > 500);   /* the gas really collides */
  CHECK(w.nb.builds > 10); /* and the neighbour list was rebuilt under it */
  world_free(&w);
  return sd_test_finish("validation_dynamics_energy");
}
