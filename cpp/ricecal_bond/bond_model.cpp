// Parallel-bond model: see docs/bonds.md for the equations and sign conventions.
#include "bond_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <unordered_map>

#include "atom.h"
#include "errors.h"
#include "fix.h"
#include "modify.h"

namespace ricecal {

namespace {

const double kPi = 3.14159265358979323846;

std::pair<long, long> key_of(long a, long b) { return std::make_pair(std::min(a, b), std::max(a, b)); }

// Per-atom seed label used by "form ... seed": all atoms share one seed with mode none.
class SeedLabel {
 public:
  SeedLabel(const FormRule &r, const std::string &path, LAMMPS_NS::Atom *atom,
            LAMMPS_NS::Modify *modify)
      : mode_(r.seed_mode), atom_(atom) {
    std::ostringstream where;
    where << path << ":" << r.line << ": ";
    if (mode_ == "molecule" && (!atom->molecule_flag || !atom->molecule))
      throw BondError(where.str() + "seed molecule: the atom style has no molecule ids");
    if (mode_ == "property") {
      for (int k = 0; k < modify->nfix; ++k) {
        LAMMPS_NS::Fix *f = modify->fix[k];
        if (std::strcmp(f->id, r.seed_name.c_str()) == 0 &&
            std::strcmp(f->style, "property/atom") == 0 && f->vector_atom) {
          values_ = f->vector_atom;
        }
      }
      if (!values_)
        throw BondError(where.str() + "seed property: no scalar fix property/atom with id '" +
                        r.seed_name + "'");
    }
  }
  double of(int i) const {
    if (mode_ == "molecule") return atom_->molecule[i];
    if (mode_ == "property") return values_[i];
    return 0.0;
  }

 private:
  std::string mode_;
  LAMMPS_NS::Atom *atom_;
  double *values_ = nullptr;
};

}  // namespace

bool BondModel::add_bond(long id1, long id2, int type, const BondParams &p,
                         LAMMPS_NS::Atom *atom) {
  if (!pairs_.insert(key_of(id1, id2)).second) return false;
  const int i = atom->map(static_cast<int>(id1)), j = atom->map(static_cast<int>(id2));
  Bond b;
  b.id1 = id1;
  b.id2 = id2;
  b.type = type;
  b.p = p;
  b.rb = p.radius > 0 ? p.radius : p.lambda * std::min(atom->radius[i], atom->radius[j]);
  b.A = kPi * b.rb * b.rb;
  b.J = 0.5 * kPi * std::pow(b.rb, 4);
  b.I = 0.5 * b.J;
  b.f1 = atom->radius[i] / (atom->radius[i] + atom->radius[j]);
  b.inv_A = 1.0 / b.A;
  b.r_over_I = b.rb / b.I;
  b.r_over_J = b.rb / b.J;
  b.kn = p.Sn * b.A;
  b.kt = p.St * b.A;
  b.ktw = p.St * b.J;
  b.kb = p.Sn * b.I;
  if (p.damp > 0) {  // fraction of the critical damping of each relative mode
    const double mi = atom->rmass[i], mj = atom->rmass[j];
    const double ri = atom->radius[i], rj = atom->radius[j];
    const double meff = mi * mj / (mi + mj);
    const double Ii = 0.4 * mi * ri * ri, Ij = 0.4 * mj * rj * rj;
    const double Ieff = Ii * Ij / (Ii + Ij);
    b.cn = 2.0 * p.damp * std::sqrt(meff * b.kn);
    b.ct = 2.0 * p.damp * std::sqrt(meff * b.kt);
    b.ctw = 2.0 * p.damp * std::sqrt(Ieff * b.ktw);
    b.cb = 2.0 * p.damp * std::sqrt(Ieff * b.kb);
  }
  const Vec3 d = Vec3(atom->x[j]) - Vec3(atom->x[i]);
  const double L = norm(d);
  if (!(L > 0)) {
    std::ostringstream os;
    os << "bond " << id1 << " " << id2 << ": atoms are at the same position";
    throw BondError(os.str());
  }
  b.n = (1.0 / L) * d;
  bonds_.push_back(b);
  return true;
}

void BondModel::add_declared(const BondDecl &d, const std::string &path, LAMMPS_NS::Atom *atom) {
  const long ids[2] = {d.id1, d.id2};
  for (long id : ids) {
    const int i = (id <= atom->map_tag_max) ? atom->map(static_cast<int>(id)) : -1;
    if (i < 0 || i >= atom->nlocal) {
      std::ostringstream os;
      os << path << ":" << d.line << ": atom id " << id << " does not exist";
      throw BondError(os.str());
    }
  }
  add_bond(d.id1, d.id2, d.type < 0 ? 0 : d.type, d.params, atom);
}

long BondModel::form(const FormRule &r, const BondParams &p, const std::string &path,
                     LAMMPS_NS::Atom *atom, LAMMPS_NS::Modify *modify) {
  const SeedLabel seed(r, path, atom, modify);
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  double *rad = atom->radius;
  std::vector<int> cand;
  double rmax = 0;
  for (int i = 0; i < nlocal; ++i) {
    const int t = atom->type[i];
    if (t == r.atom_type1 || t == r.atom_type2) {
      cand.push_back(i);
      rmax = std::max(rmax, rad[i]);
    }
  }
  if (cand.empty()) return 0;
  const double cell = std::max(2.0 * rmax + std::max(r.gap, 0.0), 1e-300);
  auto cell_of = [&](int i, int k) { return static_cast<long>(std::floor(x[i][k] / cell)); };
  auto hash = [](long a, long b, long c) { return (a * 73856093L) ^ (b * 19349663L) ^ (c * 83492791L); };
  std::unordered_map<long, std::vector<int> > grid;
  for (int i : cand) grid[hash(cell_of(i, 0), cell_of(i, 1), cell_of(i, 2))].push_back(i);
  // Candidates sorted by tag so that formation does not depend on the local atom order.
  std::sort(cand.begin(), cand.end(), [&](int a, int b) { return atom->tag[a] < atom->tag[b]; });
  long made = 0;
  for (int i : cand) {
    const long cx = cell_of(i, 0), cy = cell_of(i, 1), cz = cell_of(i, 2);
    std::vector<int> near;
    for (long a = cx - 1; a <= cx + 1; ++a)
      for (long b = cy - 1; b <= cy + 1; ++b)
        for (long c = cz - 1; c <= cz + 1; ++c) {
          auto it = grid.find(hash(a, b, c));
          if (it != grid.end()) near.insert(near.end(), it->second.begin(), it->second.end());
        }
    std::sort(near.begin(), near.end(), [&](int a, int b) { return atom->tag[a] < atom->tag[b]; });
    near.erase(std::unique(near.begin(), near.end()), near.end());
    for (int j : near) {
      if (atom->tag[j] <= atom->tag[i]) continue;
      const int ti = atom->type[i], tj = atom->type[j];
      const bool types_ok = (ti == r.atom_type1 && tj == r.atom_type2) ||
                            (ti == r.atom_type2 && tj == r.atom_type1);
      if (!types_ok || seed.of(i) != seed.of(j)) continue;
      const double L = norm(Vec3(x[j]) - Vec3(x[i]));
      if (L - rad[i] - rad[j] > r.gap) continue;
      if (add_bond(atom->tag[i], atom->tag[j], r.type, p, atom)) ++made;
    }
  }
  return made;
}

void BondModel::apply(LAMMPS_NS::Atom *atom, double **fext, double dt, bool integrate, long step,
                      double time, std::vector<BreakEvent> &breaks) {
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; ++i) fext[i][0] = fext[i][1] = fext[i][2] = 0.0;
  double **x = atom->x, **v = atom->v, **om = atom->omega, **tq = atom->torque;
  for (Bond &b : bonds_) {
    if (!b.active) continue;
    const int i = (b.id1 <= atom->map_tag_max) ? atom->map(static_cast<int>(b.id1)) : -1;
    const int j = (b.id2 <= atom->map_tag_max) ? atom->map(static_cast<int>(b.id2)) : -1;
    if (i < 0 || j < 0 || i >= nlocal || j >= nlocal) {  // an atom left the simulation
      b.active = false;
      ++nbroken_;
      breaks.push_back(BreakEvent{step, time, b.id1, b.id2, b.type, b.sigma, b.tau, "lost"});
      continue;
    }
    const Vec3 d = Vec3(x[j]) - Vec3(x[i]);
    const double L = norm(d);
    const Vec3 n = (1.0 / L) * d;
    const double di = L * b.f1;
    const Vec3 rci = di * n, rcj = -(L - di) * n;  // centre -> contact point
    const Vec3 wi(om[i]), wj(om[j]);
    const Vec3 vrel = Vec3(v[j]) + cross(wj, rcj) - Vec3(v[i]) - cross(wi, rci);
    const double vn = dot(vrel, n);
    const Vec3 vt = vrel - vn * n;
    const Vec3 wrel = wj - wi;
    const double wn = dot(wrel, n);
    const Vec3 wt = wrel - wn * n;
    const BondParams &p = b.p;
    if (integrate) {
      // carry the stored shear force and bending moment with the bond frame: tilt of the
      // axis, then spin about it by the mean spin of the two atoms (one exact rotation
      // that maps the old axis onto the new one, so Ft and Mt stay perpendicular to n)
      const FrameRotation turn(b.n, n, 0.25 * dot(wi + wj, n) * dt);
      b.Ft = turn.apply(b.Ft);
      b.Mt = turn.apply(b.Mt);
      b.n = n;
      b.Fn -= b.kn * vn * dt;
      b.Ft = b.Ft - (b.kt * dt) * vt;
      b.Mn -= b.ktw * wn * dt;
      b.Mt = b.Mt - (b.kb * dt) * wt;
      // sigma >= sigma_c and tau >= tau_c tested without square roots
      const double room_t = p.sigma_c + b.Fn * b.inv_A;              // left for |Mt| R / I
      const double room_s = p.tau_c - std::fabs(b.Mn) * b.r_over_J;  // left for |Ft| / A
      const double mt_stress2 = dot(b.Mt, b.Mt) * b.r_over_I * b.r_over_I;
      const double ft_stress2 = dot(b.Ft, b.Ft) * b.inv_A * b.inv_A;
      const bool tension = room_t <= 0 || mt_stress2 >= room_t * room_t;
      const bool shear = room_s <= 0 || ft_stress2 >= room_s * room_s;
      if (tension || shear) {
        update_stresses(b);
        b.active = false;
        ++nbroken_;
        const char *mode = tension && shear ? "tension+shear" : (tension ? "tension" : "shear");
        breaks.push_back(BreakEvent{step, time, b.id1, b.id2, b.type, b.sigma, b.tau, mode});
        continue;
      }
    }
    Vec3 F = b.Fn * n + b.Ft;
    Vec3 M = b.Mn * n + b.Mt;
    if (p.damp > 0) {
      F = F - (b.cn * vn) * n - b.ct * vt;
      M = M - (b.ctw * wn) * n - b.cb * wt;
    }
    add_to(fext[j], F);
    add_to(fext[i], -F);
    add_to(tq[j], cross(rcj, F) + M);
    add_to(tq[i], cross(rci, -F) - M);
  }
}

void update_stresses(Bond &b) {
  b.sigma = -b.Fn * b.inv_A + norm(b.Mt) * b.r_over_I;
  b.tau = norm(b.Ft) * b.inv_A + std::fabs(b.Mn) * b.r_over_J;
}

BondTotals BondModel::totals() {
  BondTotals t;
  t.nbroken = nbroken_;
  for (Bond &b : bonds_) {
    if (!b.active) continue;
    update_stresses(b);
    if (t.nbonds == 0) {  // maxima start from the first bond (stresses may be negative)
      t.sigma_max = b.sigma;
      t.tau_max = b.tau;
    }
    ++t.nbonds;
    const double ft = norm(b.Ft), mt = norm(b.Mt);
    t.energy += b.Fn * b.Fn / (2 * b.p.Sn * b.A) + ft * ft / (2 * b.p.St * b.A) +
                b.Mn * b.Mn / (2 * b.p.St * b.J) + mt * mt / (2 * b.p.Sn * b.I);
    t.fn_sum += b.Fn;
    t.ft_sum += ft;
    t.mn_sum += b.Mn;
    t.mt_sum += mt;
    t.sigma_max = std::max(t.sigma_max, b.sigma);
    t.tau_max = std::max(t.tau_max, b.tau);
  }
  return t;
}

}  // namespace ricecal
