// EDEM's standard rolling friction between multisphere seeds: at every contact between two
// different bodies, each body feels the torque  -mu_r F_n R_i w_i/|w_i|,  against its own
// spin w_i (not the two spheres' relative spin, which every LIGGGHTS 3.8 rolling model uses).
// F_n: the elastic Hertz normal force of the sphere pair, 4/3 E* sqrt(R* d) d; R_i: the
// distance from the contact point to body i's centre of mass.
//
// Applied as a Coulomb-like stick-slip limit on the body's angular momentum. M, the sum of
// mu_r F_n R_i over the body's contacts, bounds the rolling torque; the torque that would stop
// the body's spin in this step is  T_stop = -(L / dt + T_other)  (L: its angular momentum at
// the half step, T_other: the torque of every other force on it this step). The body gets
// cap T_stop when that is within M (stick: a torque below its rolling resistance holds it,
// as EDEM's torque does on average by reversing every step), and M along T_stop otherwise
// (slip: EDEM's braking torque, along the free angular momentum). In the principal frame the
// step then scales the spin the body would have without rolling friction by a factor in
// [0, 1): no component reverses and every step removes kinetic energy, so a slender seed's
// fast long-axis spin cannot explode (round X: the raw torque against w^ blew up half the
// beds) and, unlike a cap on w alone (session 13), a seed at rest is not made to creep.
//
// Applied from the fix external callback; fix multisphere sums it into the bodies in the same
// step (post_force comes before final_integrate). T_other is read from atom->f and
// atom->torque, so the deck must define the fix external after every other post_force fix
// (walls, added forces); gravity acts on a body's centre of mass and has no torque.
#ifndef RICECAL_BOND_BODY_ROLLING_H
#define RICECAL_BOND_BODY_ROLLING_H

#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
class FixMultisphere;
}  // namespace LAMMPS_NS

namespace ricecal {

struct BodyRollingTotals {
  long long contacts = 0;   // body-body sphere contacts (summed over steps)
  long long torqued = 0;    // body-steps with a rolling torque
  long long held = 0;       // of those, the ones held (stick: spin stopped within the limit)
  long long unmapped = 0;   // contact ends skipped: the body was not in the map yet
  double torque_sum = 0;    // sum of |torque| before the cap (N m, over contacts, both ends)
};

class BodyRolling {
 public:
  // mu_r > 0 (EDEM rolling coefficient), e_star > 0 (effective modulus of the pair, Pa).
  // cap: the share of the stopping torque a held body gets (0 < cap <= 1; 1 holds it still).
  BodyRolling(double mu_r, double e_star, double cap)
      : mu_r_(mu_r), e_star_(e_star), cap_(cap) {}
  // Adds the rolling torque of every current contact to atom->torque.
  void apply(LAMMPS_NS::LAMMPS *lmp);
  const BodyRollingTotals &totals() const { return totals_; }
  // Forgets the fix multisphere found (a deck's "clear" deletes it; see Driver::before_run).
  void invalidate() { ms_ = nullptr; }

 private:
  void add_contacts(LAMMPS_NS::LAMMPS *lmp);
  void add_other_torques(LAMMPS_NS::LAMMPS *lmp);
  void apply_limited(LAMMPS_NS::LAMMPS *lmp);
  int body_index(int tag);  // local index of a body by tag, -1 if not (yet) in the map

  double mu_r_, e_star_, cap_;
  LAMMPS_NS::FixMultisphere *ms_ = nullptr;
  std::vector<double> torque_;  // per local body: summed rolling torque magnitude this step
  std::vector<double> other_;   // per local body: 3 components of T_other this step
  std::vector<int> atom_;       // per local body: one of its atoms (takes the body's torque)
  BodyRollingTotals totals_;
};

}  // namespace ricecal

#endif
