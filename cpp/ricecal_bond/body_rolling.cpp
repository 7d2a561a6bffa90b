#include "body_rolling.h"

#include <cmath>
#include <cstring>
#include <string>

#include "atom.h"
#include "errors.h"
#include "fix_multisphere.h"
#include "force.h"
#include "modify.h"
#include "multisphere.h"
#include "neigh_list.h"
#include "pair.h"
#include "update.h"
#include "vec3.h"

namespace ricecal {

namespace {

LAMMPS_NS::FixMultisphere *find_multisphere(LAMMPS_NS::Modify *modify) {
  for (int k = 0; k < modify->nfix; ++k) {
    const char *style = modify->fix[k]->style;
    if (std::strncmp(style, "multisphere", 11) == 0 && (style[11] == '\0' || style[11] == '/'))
      return static_cast<LAMMPS_NS::FixMultisphere *>(modify->fix[k]);
  }
  throw BondError("ricecal_body_rolling: the deck has no 'fix multisphere'");
}

}  // namespace

void BodyRolling::apply(LAMMPS_NS::LAMMPS *lmp) {
  if (!ms_) ms_ = find_multisphere(lmp->modify);
  const int nbody = ms_->data().n_body();
  torque_.assign(nbody, 0.0);
  atom_.assign(nbody, -1);
  add_contacts(lmp);
  add_other_torques(lmp);
  apply_limited(lmp);
}

// A body inserted in this step is not in the body map until the next neighbour list build:
// it gets its first rolling torque then.
int BodyRolling::body_index(int tag) {
  LAMMPS_NS::Multisphere &bodies = ms_->data();
  const int ib = tag <= bodies.tag_max_body() ? bodies.map(tag) : -1;
  return ib >= 0 && bodies.tag(ib) == tag ? ib : -1;
}

// Sums mu_r F_n R_i over every contact of each body with another body.
void BodyRolling::add_contacts(LAMMPS_NS::LAMMPS *lmp) {
  LAMMPS_NS::Pair *pair = lmp->force->pair;
  if (!pair || !pair->list) throw BondError("ricecal_body_rolling: the deck has no pair style");
  LAMMPS_NS::NeighList *list = pair->list;
  LAMMPS_NS::Atom *atom = lmp->atom;
  double **x = atom->x;
  const double *rad = atom->radius;
  const int nlocal = atom->nlocal;
  LAMMPS_NS::Multisphere &bodies = ms_->data();
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const int bi = ms_->belongs_to(i);
    if (bi < 0) continue;
    const int *neigh = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; ++jj) {
      const int j = neigh[jj] & NEIGHMASK;
      const int bj = ms_->belongs_to(j);
      if (bj < 0 || bj == bi) continue;
      const Vec3 xj(x[j]), d = Vec3(x[i]) - xj;
      const double rsq = dot(d, d), rsum = rad[i] + rad[j];
      if (rsq >= rsum * rsum) continue;
      if (j >= nlocal)  // a torque on a ghost would be lost (reverse comm is already done)
        throw BondError("ricecal_body_rolling: contact across a periodic or processor "
                        "boundary; the box must be non-periodic, on one process");
      const double r = std::sqrt(rsq), overlap = rsum - r;
      const double r_eff = rad[i] * rad[j] / rsum;
      const double fn = 4.0 / 3.0 * e_star_ * std::sqrt(r_eff * overlap) * overlap;
      // the contact point: on the line of centres, in the middle of the overlap
      const double s = (rad[j] - 0.5 * overlap) / r;
      const Vec3 c = xj + s * d;
      const int ends[2] = {i, j}, tags[2] = {bi, bj};
      for (int e = 0; e < 2; ++e) {
        const int ib = body_index(tags[e]);
        if (ib < 0) {
          ++totals_.unmapped;
          continue;
        }
        double xcm[3];
        bodies.xcm(xcm, ib);
        const double torque = mu_r_ * fn * norm(c - Vec3(xcm));
        torque_[ib] += torque;
        atom_[ib] = ends[e];
        totals_.torque_sum += torque;
      }
      ++totals_.contacts;
    }
  }
}

// T_other of every body with a contact: the torque about its centre of mass of the forces and
// torques its atoms carry so far this step, summed as fix multisphere will sum them.
void BodyRolling::add_other_torques(LAMMPS_NS::LAMMPS *lmp) {
  LAMMPS_NS::Atom *atom = lmp->atom;
  LAMMPS_NS::Multisphere &bodies = ms_->data();
  other_.assign(3 * torque_.size(), 0.0);
  for (int i = 0; i < atom->nlocal; ++i) {
    const int tag = ms_->belongs_to(i);
    if (tag < 0) continue;
    const int ib = body_index(tag);
    if (ib < 0 || atom_[ib] < 0) continue;
    double xcm[3];
    bodies.xcm(xcm, ib);  // a non-periodic box (checked in add_contacts): x needs no unmap
    const Vec3 arm = Vec3(atom->x[i]) - Vec3(xcm);
    add_to(&other_[3 * ib], cross(arm, Vec3(atom->f[i])) + Vec3(atom->torque[i]));
  }
}

// Gives each body with a contact its rolling torque: the stopping torque (times cap) within
// the limit M, else M along it, as the header explains.
void BodyRolling::apply_limited(LAMMPS_NS::LAMMPS *lmp) {
  LAMMPS_NS::Multisphere &bodies = ms_->data();
  double **t = lmp->atom->torque;
  const double dt = lmp->update->dt;
  for (size_t ib = 0; ib < torque_.size(); ++ib) {
    if (atom_[ib] < 0) continue;
    double momentum[3];
    bodies.angmom(momentum, static_cast<int>(ib));
    const Vec3 stop = -((1.0 / dt) * Vec3(momentum) + Vec3(&other_[3 * ib]));
    const Vec3 wanted = cap_ * stop;
    const double size = norm(wanted), limit = torque_[ib];
    if (!(size > 0.0)) continue;  // no spin and no torque: EDEM applies none
    ++totals_.torqued;
    if (size <= limit) {
      ++totals_.held;
      add_to(t[atom_[ib]], wanted);
    } else {
      add_to(t[atom_[ib]], (limit / size) * wanted);
    }
  }
}

}  // namespace ricecal
