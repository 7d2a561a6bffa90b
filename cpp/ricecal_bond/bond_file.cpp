// Bond file reader: every number is validated before it reaches the model.
#include "bond_file.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

#include "errors.h"

namespace ricecal {

namespace {

struct Ctx {
  const std::string &path;
  int line;
  [[noreturn]] void fail(const std::string &msg) const {
    std::ostringstream os;
    os << path << ":" << line << ": " << msg;
    throw BondError(os.str());
  }
};

double parse_real(const Ctx &c, const std::string &key, const std::string &tok, bool allow_inf) {
  const char *s = tok.c_str();
  char *end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || errno == ERANGE || std::isnan(v))
    c.fail(key + ": not a number: '" + tok + "'");
  if (std::isinf(v) && !(allow_inf && v > 0)) c.fail(key + ": must be finite: '" + tok + "'");
  return v;
}

long parse_int(const Ctx &c, const std::string &key, const std::string &tok) {
  const char *s = tok.c_str();
  char *end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (end == s || *end != '\0' || errno == ERANGE) c.fail(key + ": not an integer: '" + tok + "'");
  return v;
}

bool is_int_token(const std::string &tok) {
  if (tok.empty()) return false;
  size_t k = (tok[0] == '+' || tok[0] == '-') ? 1 : 0;
  if (k == tok.size()) return false;
  for (; k < tok.size(); ++k)
    if (tok[k] < '0' || tok[k] > '9') return false;
  return true;
}

// Parses "key value ..." pairs starting at toks[first] into a complete parameter set.
BondParams parse_params(const Ctx &c, const std::vector<std::string> &toks, size_t first) {
  BondParams p;
  std::set<std::string> seen;
  if ((toks.size() - first) % 2 != 0) c.fail("parameters must be 'key value' pairs");
  for (size_t k = first; k < toks.size(); k += 2) {
    const std::string &key = toks[k], &val = toks[k + 1];
    if (!seen.insert(key).second) c.fail(key + ": given twice");
    if (key == "Sn") p.Sn = parse_real(c, key, val, false);
    else if (key == "St") p.St = parse_real(c, key, val, false);
    else if (key == "sigma_c") p.sigma_c = parse_real(c, key, val, true);
    else if (key == "tau_c") p.tau_c = parse_real(c, key, val, true);
    else if (key == "radius") p.radius = parse_real(c, key, val, false);
    else if (key == "lambda") p.lambda = parse_real(c, key, val, false);
    else if (key == "damp") p.damp = parse_real(c, key, val, false);
    else if (key == "rate_exponent") p.rate_exponent = parse_real(c, key, val, false);
    else if (key == "rate_reference") p.rate_reference = parse_real(c, key, val, false);
    else c.fail("unknown bond parameter '" + key + "'");
  }
  const char *required[] = {"Sn", "St", "sigma_c", "tau_c"};
  for (const char *r : required)
    if (!seen.count(r)) c.fail(std::string("missing bond parameter ") + r);
  if (seen.count("radius") == seen.count("lambda")) c.fail("give exactly one of radius, lambda");
  if (!(p.Sn > 0)) c.fail("Sn: must be > 0");
  if (!(p.St > 0)) c.fail("St: must be > 0");
  if (!(p.sigma_c > 0)) c.fail("sigma_c: must be > 0");
  if (!(p.tau_c > 0)) c.fail("tau_c: must be > 0");
  if (seen.count("radius") && !(p.radius > 0)) c.fail("radius: must be > 0");
  if (seen.count("lambda") && !(p.lambda > 0)) c.fail("lambda: must be > 0");
  if (!(p.damp >= 0)) c.fail("damp: must be >= 0");
  if (seen.count("rate_exponent") != seen.count("rate_reference"))
    c.fail(seen.count("rate_exponent") ? "rate_exponent: needs rate_reference"
                                       : "rate_reference: needs rate_exponent");
  if (!(p.rate_exponent >= 0 && p.rate_exponent <= 10)) c.fail("rate_exponent: must be in [0, 10]");
  if (!(p.rate_reference > 0)) c.fail("rate_reference: must be > 0");
  return p;
}

FormRule parse_form(const Ctx &c, const std::vector<std::string> &toks,
                    const std::map<int, BondParams> &types) {
  FormRule r;
  r.line = c.line;
  std::set<std::string> seen;
  size_t k = 1;
  while (k < toks.size()) {
    const std::string &key = toks[k];
    if (!seen.insert(key).second) c.fail("form: " + key + " given twice");
    if (key == "step" && k + 1 < toks.size()) {
      r.step = parse_int(c, "step", toks[k + 1]);
      if (r.step < 0) c.fail("step: must be >= 0");
      k += 2;
    } else if (key == "atom_types" && k + 2 < toks.size()) {
      r.atom_type1 = static_cast<int>(parse_int(c, "atom_types", toks[k + 1]));
      r.atom_type2 = static_cast<int>(parse_int(c, "atom_types", toks[k + 2]));
      if (r.atom_type1 < 1 || r.atom_type2 < 1) c.fail("atom_types: must be >= 1");
      k += 3;
    } else if (key == "gap" && k + 1 < toks.size()) {
      r.gap = parse_real(c, "gap", toks[k + 1], false);
      k += 2;
    } else if (key == "type" && k + 1 < toks.size()) {
      r.type = static_cast<int>(parse_int(c, "type", toks[k + 1]));
      if (!types.count(r.type)) c.fail("type: bond type " + toks[k + 1] + " is not declared above");
      k += 2;
    } else if (key == "seed" && k + 1 < toks.size()) {
      r.seed_mode = toks[k + 1];
      if (r.seed_mode == "property") {
        if (k + 2 >= toks.size()) c.fail("seed property: needs a fix property/atom id");
        r.seed_name = toks[k + 2];
        k += 3;
      } else if (r.seed_mode == "none" || r.seed_mode == "molecule") {
        k += 2;
      } else {
        c.fail("seed: expected none, molecule or property NAME, got '" + r.seed_mode + "'");
      }
    } else {
      c.fail("form: unknown or incomplete keyword '" + key + "'");
    }
  }
  const char *required[] = {"step", "atom_types", "gap", "type"};
  for (const char *q : required)
    if (!seen.count(q)) c.fail(std::string("form: missing keyword ") + q);
  return r;
}

}  // namespace

BondFile read_bond_file(const std::string &path) {
  BondFile bf;
  bf.path = path;
  std::ifstream in(path.c_str());
  if (!in) throw BondError(path + ": cannot open bond file");
  std::string raw;
  Ctx c{path, 0};
  std::set<std::pair<long, long> > pairs;
  while (std::getline(in, raw)) {
    ++c.line;
    const size_t hash = raw.find('#');
    if (hash != std::string::npos) raw.erase(hash);
    std::istringstream ls(raw);
    std::vector<std::string> toks;
    std::string t;
    while (ls >> t) toks.push_back(t);
    if (toks.empty()) continue;
    if (toks[0] == "type") {
      if (toks.size() < 2) c.fail("type: missing bond type number");
      const long id = parse_int(c, "type", toks[1]);
      if (id < 1) c.fail("type: must be >= 1");
      if (bf.types.count(static_cast<int>(id))) c.fail("type " + toks[1] + ": declared twice");
      bf.types[static_cast<int>(id)] = parse_params(c, toks, 2);
    } else if (toks[0] == "form") {
      bf.forms.push_back(parse_form(c, toks, bf.types));
    } else if (is_int_token(toks[0])) {
      if (toks.size() < 3) c.fail("bond line needs 'id1 id2 type' or 'id1 id2 key value ...'");
      BondDecl b;
      b.line = c.line;
      b.id1 = parse_int(c, "id1", toks[0]);
      b.id2 = parse_int(c, "id2", toks[1]);
      if (b.id1 < 1 || b.id2 < 1) c.fail("atom ids must be >= 1");
      if (b.id1 == b.id2) c.fail("a bond needs two different atoms");
      std::pair<long, long> key(std::min(b.id1, b.id2), std::max(b.id1, b.id2));
      if (!pairs.insert(key).second) c.fail("bond " + toks[0] + " " + toks[1] + " declared twice");
      if (toks.size() == 3) {
        b.type = static_cast<int>(parse_int(c, "bond type", toks[2]));
        if (!bf.types.count(b.type)) c.fail("bond type " + toks[2] + " is not declared above");
        b.params = bf.types[b.type];
      } else {
        b.params = parse_params(c, toks, 2);
      }
      bf.bonds.push_back(b);
    } else {
      c.fail("unknown line start '" + toks[0] + "' (expected type, form or an atom id)");
    }
  }
  return bf;
}

}  // namespace ricecal
