#include "spacecraft.hpp"

#include "json_file.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace orbiflex {

using nlohmann::json;

std::vector<std::string> BodySpec::coordinateNames() const {
  std::vector<std::string> names;
  if (kind == BodyKind::Beam) {
    for (const char* dir : {"P", "Q"})
      for (int r = 1; r <= modesS; ++r) names.push_back(dir + std::to_string(r));
  } else if (kind == BodyKind::Plate) {
    for (int s = 1; s <= modesS; ++s)
      for (int t = 1; t <= modesT; ++t) names.push_back("H" + std::to_string(s) + "_" + std::to_string(t));
  } else if (kind == BodyKind::Modal) {
    for (int r = 1; r <= modeCount(); ++r) names.push_back("E" + std::to_string(r));
  }
  return names;
}

int ModalData::nodeAt(const Eigen::Vector3d& p) const {
  double extent = 1.0;
  for (const Eigen::Vector3d& node : nodes) extent = std::max(extent, node.norm());
  const double tolerance = 1e-6 * extent;  // m: a joint or the root given to about six digits
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if ((nodes[i] - p).norm() <= tolerance) return static_cast<int>(i);
  return -1;
}

namespace {

[[noreturn]] void fail(const std::string& field, const std::string& rule, double got) {
  std::ostringstream os;
  os << field << " must be " << rule << " (got " << got << ")";
  throw std::invalid_argument(os.str());
}

void requirePositive(const std::string& field, double v) {
  if (!(std::isfinite(v) && v > 0)) fail(field, "> 0", v);
}
void requireFinite(const std::string& field, double v) {
  if (!std::isfinite(v)) fail(field, "finite", v);
}

const json& member(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw std::invalid_argument(where + "." + key + " is missing");
  return j.at(key);
}

double number(const json& j, const std::string& key, const std::string& where, double fallback) {
  if (!j.contains(key) || j.at(key).is_null()) return fallback;
  const json& v = j.at(key);
  if (!v.is_number()) throw std::invalid_argument(where + "." + key + " must be a number");
  return v.get<double>();
}

Eigen::Vector3d vector3(const json& j, const std::string& key, const std::string& where) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (!j.contains(key) || j.at(key).is_null()) return v;
  const json& a = j.at(key);
  if (!a.is_array() || a.size() != 3) throw std::invalid_argument(where + "." + key + " must be a list of 3 numbers");
  for (int i = 0; i < 3; ++i) v(i) = a.at(i).get<double>();
  return v;
}

BodyKind kindFrom(const std::string& s, const std::string& where) {
  if (s == "rigid") return BodyKind::Rigid;
  if (s == "point_mass") return BodyKind::PointMass;
  if (s == "beam") return BodyKind::Beam;
  if (s == "plate") return BodyKind::Plate;
  if (s == "modal") return BodyKind::Modal;
  throw std::invalid_argument(where + ".kind must be rigid, point_mass, beam, plate or modal (got " + s + ")");
}

// The normalized modal block: nodes (n x 3), mass (n) or mass_matrix ({rows, cols, values}: the
// upper triangle's nonzeros of the 6n x 6n consistent mass), inertia (n x 3 x 3 or null),
// shapes (k x n x 6), frequency (k), damping (k), output_nodes.
ModalData readModal(const json& jm, const std::string& where) {
  ModalData m;
  for (const json& node : member(jm, "nodes", where)) m.nodes.emplace_back(node.at(0), node.at(1), node.at(2));
  const int n = static_cast<int>(m.nodes.size());
  if (jm.contains("mass_matrix") && !jm.at("mass_matrix").is_null()) {
    const json& jM = jm.at("mass_matrix");
    const json &rows = member(jM, "rows", where + ".mass_matrix"), &cols = member(jM, "cols", where + ".mass_matrix"),
               &values = member(jM, "values", where + ".mass_matrix");
    if (rows.size() != cols.size() || rows.size() != values.size() || values.empty())
      throw std::invalid_argument(where + ".mass_matrix: rows, cols and values must be non-empty and of one length");
    for (std::size_t e = 0; e < values.size(); ++e) {
      const MassEntry entry{rows.at(e).get<int>(), cols.at(e).get<int>(), values.at(e).get<double>()};
      if (entry.row < 0 || entry.row > entry.col || entry.col >= 6 * n || !std::isfinite(entry.value))
        throw std::invalid_argument(where + ".mass_matrix: entry " + std::to_string(e) +
                                    " must be finite with 0 <= row <= col < 6 n (the upper triangle)");
      m.massMatrix.push_back(entry);
    }
  } else {
    for (const json& mass : member(jm, "mass", where)) m.mass.push_back(mass.get<double>());
  }
  if (jm.contains("inertia") && !jm.at("inertia").is_null())
    for (const json& J : jm.at("inertia")) {
      Eigen::Matrix3d tensor;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) tensor(i, k) = J.at(i).at(k).get<double>();
      m.inertia.push_back(tensor);
    }
  for (const json& f : member(jm, "frequency", where)) m.frequency.push_back(f.get<double>());
  for (const json& z : member(jm, "damping", where)) m.damping.push_back(z.get<double>());
  const json& shapes = member(jm, "shapes", where);
  const int k = static_cast<int>(m.frequency.size());
  if (static_cast<int>(shapes.size()) != k || (!m.consistent() && static_cast<int>(m.mass.size()) != n) ||
      static_cast<int>(m.damping.size()) != k || (!m.inertia.empty() && static_cast<int>(m.inertia.size()) != n))
    throw std::invalid_argument(where + ": the sizes of nodes, mass, inertia, shapes, frequency and damping disagree");
  m.shapes.assign(n, Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, k));
  for (int r = 0; r < k; ++r) {
    if (static_cast<int>(shapes.at(r).size()) != n) throw std::invalid_argument(where + ".shapes must be k x n x 6");
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 6; ++c) m.shapes[i](c, r) = shapes.at(r).at(i).at(c).get<double>();
  }
  if (jm.contains("output_nodes"))
    for (const json& i : jm.at("output_nodes")) m.outputNodes.push_back(i.get<int>());
  return m;
}

BodySpec readBody(const json& jb, const json& all) {
  BodySpec b;
  b.name = member(jb, "name", "body").get<std::string>();
  const std::string w = b.name;
  b.kind = kindFrom(member(jb, "kind", w).get<std::string>(), w);
  if (jb.contains("parent") && !jb.at("parent").is_null()) {
    const std::string p = jb.at("parent").get<std::string>();
    for (std::size_t i = 0; i < all.size(); ++i)
      if (all[i].at("name").get<std::string>() == p) b.parent = static_cast<int>(i);
    if (b.parent < 0) throw std::invalid_argument(w + ".parent names no body (got " + p + ")");
  }
  b.mass = number(jb, "mass", w, 0);
  if (jb.contains("inertia") && !jb.at("inertia").is_null()) {
    const json& in = jb.at("inertia");
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) b.inertia(i, k) = in.at(i).at(k).get<double>();
  }
  b.cm = vector3(jb, "cm", w);
  b.attach = vector3(jb, "attach", w);
  b.orientation = vector3(jb, "orientation", w);
  b.length = number(jb, "length", w, 0);
  b.width = number(jb, "width", w, 0);
  b.frequency = number(jb, "frequency", w, 0);
  b.stiffnessFromFrequency = b.frequency > 0;
  if (jb.contains("EI") && !jb.at("EI").is_null()) {
    b.EI_y = jb.at("EI").at(0).get<double>();
    b.EI_z = jb.at("EI").at(1).get<double>();
  }
  b.D = number(jb, "D", w, 0);
  b.poisson = number(jb, "poisson", w, 0.3);
  b.damping = number(jb, "damping", w, 0);
  if (jb.contains("modes") && jb.at("modes").is_array() && !jb.at("modes").empty()) {
    b.modesS = jb.at("modes").at(0).get<int>();
    b.modesT = jb.at("modes").size() > 1 ? jb.at("modes").at(1).get<int>() : 0;
  }
  if (jb.contains("thermal") && jb.at("thermal").is_object())
    b.thermalLength = number(jb.at("thermal"), "reference_length", w + ".thermal", 0);
  if (jb.contains("slew") && jb.at("slew").is_object()) {
    const json& s = jb.at("slew");
    b.slew.active = true;
    b.slew.axis = s.value("axis", 1);
    b.slew.table = s.value("profile", std::string("sine_ramp")) == "table";
    b.slew.angle = number(s, "angle", w + ".slew", 0);
    b.slew.duration = number(s, "duration", w + ".slew", 0);
    b.slew.start = number(s, "start", w + ".slew", 0);
    if (b.slew.table)
      for (const json& row : s.at("table")) {
        b.slew.times.push_back(row.at(0).get<double>());
        b.slew.angles.push_back(row.at(1).get<double>());
      }
  }
  if (jb.contains("deploy") && jb.at("deploy").is_object()) {
    const json& d = jb.at("deploy");
    b.deploy.active = true;
    b.deploy.fromLength = number(d, "from_length", w + ".deploy", 0);
    b.deploy.toLength = number(d, "to_length", w + ".deploy", 0);
    b.deploy.start = number(d, "start", w + ".deploy", 0);
    b.deploy.duration = number(d, "duration", w + ".deploy", 0);
    b.deploy.smooth = d.value("profile", std::string("constant_rate")) == "sine_ramp";
  }
  if (b.kind == BodyKind::Modal) b.modal = readModal(member(jb, "modal", w), w + ".modal");
  if (jb.contains("surface") && jb.at("surface").is_object()) {
    const json& f = jb.at("surface");
    const std::string where = w + ".surface";
    b.surface.active = true;
    b.surface.absorbed = number(f, "absorbed", where, 1);
    b.surface.specular = number(f, "specular", where, 0);
    b.surface.diffuse = number(f, "diffuse", where, 0);
    b.surface.dragCoefficient = number(f, "drag_coefficient", where, 2.2);
    b.surface.diameter = number(f, "diameter", where, 0);
    if (f.contains("facets") && f.at("facets").is_array())
      for (std::size_t i = 0; i < f.at("facets").size(); ++i) {
        const json& jf = f.at("facets").at(i);
        const std::string at = where + ".facets[" + std::to_string(i) + "]";
        SurfaceSpec::Facet facet;
        facet.area = number(jf, "area", at, 0);
        facet.normal = vector3(jf, "normal", at);
        facet.position = vector3(jf, "position", at);
        b.surface.facets.push_back(facet);
      }
  }
  if (jb.contains("initial") && jb.at("initial").is_object())
    for (auto it = jb.at("initial").begin(); it != jb.at("initial").end(); ++it)
      b.initial[it.key()] = it.value().get<double>();
  return b;
}

// The harness validated the file (naming it and the array); these are the core's own guards.
void validateModal(const BodySpec& b, bool central) {
  const std::string& n = b.name;
  const ModalData& m = b.modal;
  if (central) throw std::invalid_argument(n + ".kind: a modal body is an appendage (cantilevered at its origin)");
  if (m.frequency.empty()) throw std::invalid_argument(n + ".modal must have at least one mode");
  if (b.slew.active || b.deploy.active || b.thermalLength > 0)
    throw std::invalid_argument(n + ": thermal, slew and deploy are not supported on a modal body");
  for (std::size_t r = 0; r < m.frequency.size(); ++r) {
    requirePositive(n + ".modal.frequency[" + std::to_string(r) + "]", m.frequency[r]);
    if (r > 0 && m.frequency[r] < m.frequency[r - 1]) fail(n + ".modal.frequency", "sorted (non-decreasing)", m.frequency[r]);
    if (!(m.damping[r] >= 0 && std::isfinite(m.damping[r]))) fail(n + ".damping", ">= 0", m.damping[r]);
  }
  if (m.consistent() && !m.inertia.empty())
    throw std::invalid_argument(n + ".modal: a consistent mass_matrix carries the rotary inertia; give no inertia with it");
  for (std::size_t i = 0; i < m.mass.size(); ++i)
    if (!(m.mass[i] >= 0 && std::isfinite(m.mass[i]))) fail(n + ".modal.mass[" + std::to_string(i) + "]", ">= 0", m.mass[i]);
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    if (!m.nodes[i].allFinite() || !m.shapes[i].allFinite() || (!m.inertia.empty() && !m.inertia[i].allFinite()))
      throw std::invalid_argument(n + ".modal: node " + std::to_string(i) + " has a non-finite value");
  }
  if (m.nodeAt(Eigen::Vector3d::Zero()) < 0)
    throw std::invalid_argument(n + ".modal.nodes: no node at the body origin, where the FE model is constrained");
  for (int i : m.outputNodes)
    if (i < 0 || i >= static_cast<int>(m.nodes.size())) fail(n + ".output_nodes", "node indices", i);
}

}  // namespace

namespace {
// A surface's coefficients and geometry (issue 12).
void validateSurface(const BodySpec& b) {
  const SurfaceSpec& f = b.surface;
  const std::string w = b.name + ".surface";
  const double c[3] = {f.absorbed, f.specular, f.diffuse};
  const char* names[3] = {"absorbed", "specular", "diffuse"};
  for (int i = 0; i < 3; ++i)
    if (!(c[i] >= 0 && c[i] <= 1)) fail(w + "." + names[i], "in [0, 1]", c[i]);
  if (std::abs(c[0] + c[1] + c[2] - 1) > 1e-9) fail(w + ": absorbed + specular + diffuse", "1", c[0] + c[1] + c[2]);
  if (!(f.dragCoefficient >= 0 && std::isfinite(f.dragCoefficient))) fail(w + ".drag_coefficient", ">= 0", f.dragCoefficient);
  switch (b.kind) {
    case BodyKind::Beam: requirePositive(w + ".diameter", f.diameter); break;
    case BodyKind::Plate: break;  // both faces, l w
    case BodyKind::Rigid:
      if (f.facets.empty()) throw std::invalid_argument(w + ".facets must list at least one facet of rigid body " + b.name);
      for (std::size_t i = 0; i < f.facets.size(); ++i) {
        const std::string at = w + ".facets[" + std::to_string(i) + "]";
        requirePositive(at + ".area", f.facets[i].area);
        if (!(std::abs(f.facets[i].normal.norm() - 1) < 1e-6)) fail(at + ".normal's norm", "1", f.facets[i].normal.norm());
        for (int a = 0; a < 3; ++a) requireFinite(at + ".position", f.facets[i].position(a));
      }
      break;
    case BodyKind::PointMass: throw std::invalid_argument(w + ": a point mass has no surface");
    case BodyKind::Modal: throw std::invalid_argument(w + ": the environment on a modal (FE) body is not supported yet");
  }
}
}  // namespace

void Spacecraft::validate() const {
  requirePositive("orbit.period", orbit.period);
  if (!(orbit.eccentricity >= 0 && orbit.eccentricity < 1)) fail("orbit.eccentricity", "in [0, 1)", orbit.eccentricity);
  requireFinite("orbit.true_anomaly_start", orbit.trueAnomalyStart);
  for (int i = 0; i < 3; ++i) {
    requireFinite("initial attitude", attitude(i));
    requireFinite("initial attitude rate", attitudeRate(i));
    requireFinite("initial.omega", initialOmega(i));
  }
  for (int i = 0; i < 4; ++i) requireFinite("initial.quaternion", initialQuaternion(i));
  if ((initialQuaternionGiven || initialOmegaGiven) && !quaternion())
    throw std::invalid_argument("initial.quaternion and initial.omega need attitude: quaternion");
  // a unit quaternion to the digits a user types (it is normalized when used)
  if (std::abs(initialQuaternion.norm() - 1.0) > 1e-6) fail("initial.quaternion's norm", "1", initialQuaternion.norm());
  if (bodies.empty()) throw std::invalid_argument("bodies must list at least the central body");
  requirePositive("environment.solar_pressure_1au", environment.solarPressureAt1AU);
  if (environment.density >= 0 || !std::isfinite(environment.density)) requirePositive("environment.density", environment.density);
  if (environment.solarPressure || environment.drag) {
    bool any = false;
    for (const BodySpec& b : bodies) any = any || b.surface.active;
    if (!any)
      throw std::invalid_argument(std::string("environment.") + (environment.solarPressure ? "solar_pressure" : "drag") +
                                  " is on but no body declares a surface");
  }
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const BodySpec& b = bodies[k];
    const std::string& n = b.name;
    if ((k == 0) != (b.parent < 0)) throw std::invalid_argument(n + ".parent: only the first body has no parent");
    requirePositive(n + ".mass", b.mass);
    if (k == 0 && b.kind == BodyKind::PointMass) throw std::invalid_argument(n + ".kind: the central body cannot be a point mass");
    for (int i = 0; i < 3; ++i) {
      requireFinite(n + ".attach", b.attach(i));
      requireFinite(n + ".orientation", b.orientation(i));
      requireFinite(n + ".cm", b.cm(i));
    }
    if (b.kind == BodyKind::Rigid) {
      if (!b.inertia.allFinite()) throw std::invalid_argument(n + ".inertia must be finite");
      const double tol = 1e-9 * std::max(1.0, b.inertia.cwiseAbs().maxCoeff());
      if ((b.inertia - b.inertia.transpose()).cwiseAbs().maxCoeff() > tol)
        throw std::invalid_argument(n + ".inertia must be symmetric");
      const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(b.inertia).eigenvalues();
      for (int i = 0; i < 3; ++i) {
        if (p(i) < -tol) fail(n + ".inertia principal moment", ">= 0", p(i));
        if (p((i + 1) % 3) + p((i + 2) % 3) < p(i) - tol)
          fail(n + ".inertia principal moments", "satisfy the triangle inequality; largest", p(i));
      }
    }
    if (b.flexible()) {
      requirePositive(n + ".length", b.length);
      if (b.kind == BodyKind::Plate) requirePositive(n + ".width", b.width);
      if (b.modesS < 1) fail(n + ".modes", ">= 1", b.modesS);
      if (b.kind == BodyKind::Plate && b.modesT < 1) fail(n + ".modes[1]", ">= 1", b.modesT);
      if (b.modesS > 12 || b.modesT > 12) fail(n + ".modes", "<= 12", std::max(b.modesS, b.modesT));
      if (b.stiffnessFromFrequency) requirePositive(n + ".frequency", b.frequency);
      else if (b.kind == BodyKind::Beam) { requirePositive(n + ".EI[0]", b.EI_y); requirePositive(n + ".EI[1]", b.EI_z); }
      else requirePositive(n + ".D", b.D);
      if (!(b.poisson > -1 && b.poisson < 0.5)) fail(n + ".poisson", "in (-1, 0.5)", b.poisson);
      if (!(b.damping >= 0 && std::isfinite(b.damping))) fail(n + ".damping", ">= 0", b.damping);
      const auto names = b.coordinateNames();
      for (const auto& [key, value] : b.initial) {
        std::string base = key;
        if (base.size() > 5 && base.compare(base.size() - 5, 5, "_rate") == 0) base.resize(base.size() - 5);
        if (std::find(names.begin(), names.end(), base) == names.end())
          throw std::invalid_argument(n + ".initial." + key + " is not a coordinate of " + n);
        requireFinite(n + ".initial." + key, value);
      }
    }
    if (b.kind == BodyKind::Modal) validateModal(b, k == 0);
    if (b.thermalLength < 0 || !std::isfinite(b.thermalLength)) fail(n + ".thermal.reference_length", "> 0", b.thermalLength);
    if (b.thermalLength > 0 && !b.flexible()) throw std::invalid_argument(n + ".thermal is not allowed on a rigid body");
    if (b.surface.active) validateSurface(b);
    if (b.slew.active) {
      if (k == 0) throw std::invalid_argument(n + ".slew: the central body cannot slew");
      if (b.slew.axis < 0 || b.slew.axis > 2) fail(n + ".slew.axis", "0, 1 or 2", b.slew.axis);
      try {
        SlewProfile check(b.slew);  // throws on a profile that is not smooth or ordered
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(n + "." + e.what());
      }
    }
    if (b.deploy.active) {
      if (k == 0 || !b.flexible()) throw std::invalid_argument(n + ".deploy: only a beam or plate appendage deploys");
      requirePositive(n + ".deploy.from_length", b.deploy.fromLength);
      requirePositive(n + ".deploy.to_length", b.deploy.toLength);
      requirePositive(n + ".deploy.duration", b.deploy.duration);
      if (b.deploy.fromLength > b.length * (1 + 1e-12)) fail(n + ".deploy.from_length", "<= length " + std::to_string(b.length), b.deploy.fromLength);
      if (b.deploy.toLength > b.length * (1 + 1e-12)) fail(n + ".deploy.to_length", "<= length " + std::to_string(b.length), b.deploy.toLength);
      if (b.slew.active || b.thermalLength > 0) throw std::invalid_argument(n + ".deploy cannot be combined with slew or thermal");
      for (const BodySpec& c : bodies)
        if (c.parent == static_cast<int>(k)) throw std::invalid_argument(n + ".deploy: a deploying body carries no other body (" + c.name + ")");
    }
    if (b.parent >= 0) {
      const BodySpec& p = bodies[b.parent];
      const double x = b.attach(0);
      if (p.kind == BodyKind::Modal && p.modal.nodeAt(b.attach) < 0)
        throw std::invalid_argument(n + ".attach must be a node of the modal body " + p.name +
                                    " (a child joins an FE model at a node)");
      if (p.kind == BodyKind::Beam || p.kind == BodyKind::Plate) {
        const double lo = b.parent == 0 ? -0.5 * p.length : 0.0, hi = b.parent == 0 ? 0.5 * p.length : p.length;
        const double tol = 1e-9 * p.length;
        if (x < lo - tol || x > hi + tol) fail(n + ".attach[0]", "within " + p.name + " (x in [" + std::to_string(lo) + ", " + std::to_string(hi) + "])", x);
        if (p.kind == BodyKind::Beam && (std::abs(b.attach(1)) > tol || std::abs(b.attach(2)) > tol))
          throw std::invalid_argument(n + ".attach must lie on the axis of beam " + p.name + " (y = z = 0)");
        if (p.kind == BodyKind::Plate && (std::abs(b.attach(1)) > 0.5 * p.width + tol || std::abs(b.attach(2)) > tol))
          throw std::invalid_argument(n + ".attach must lie on plate " + p.name);
      }
    }
  }
}

Spacecraft readSpacecraft(const std::string& jsonPath) {
  const json j = readJsonFile(jsonPath);
  try {
    Spacecraft sc;
    sc.name = j.value("name", std::string("spacecraft"));
    sc.description = j.value("description", std::string());
    const json& o = member(j, "orbit", "spacecraft");
    sc.orbit.period = number(o, "period", "orbit", 0);
    sc.orbit.eccentricity = number(o, "eccentricity", "orbit", 0);
    sc.orbit.trueAnomalyStart = number(o, "true_anomaly_start", "orbit", 0);
    sc.orbit.ascendingNode = number(o, "ascending_node", "orbit", 0);
    sc.orbit.inclination = number(o, "inclination", "orbit", 0);
    sc.orbit.perigeeArgument = number(o, "perigee_argument", "orbit", 0);
    sc.orbit.frozen = o.value("frozen", false);
    if (j.contains("initial")) {
      const json& ini = j.at("initial");
      const char* names[3] = {"pitch", "roll", "yaw"};
      for (int i = 0; i < 3; ++i) {
        sc.attitude(i) = number(ini, names[i], "initial", 0);
        sc.attitudeRate(i) = number(ini, std::string(names[i]) + "_rate", "initial", 0);
      }
      if ((sc.initialQuaternionGiven = ini.contains("quaternion"))) {
        const json& w = ini.at("quaternion");
        if (!w.is_array() || w.size() != 4) throw std::invalid_argument("initial.quaternion must be [w, x, y, z]");
        for (int i = 0; i < 4; ++i) sc.initialQuaternion(i) = w.at(i).get<double>();
      }
      if ((sc.initialOmegaGiven = ini.contains("omega"))) sc.initialOmega = vector3(ini, "omega", "initial");
    }
    const std::string attitude = j.value("attitude", std::string("euler"));
    if (attitude != "euler" && attitude != "quaternion")
      throw std::invalid_argument("attitude must be euler or quaternion (got " + attitude + ")");
    sc.attitudeCoordinates = attitude == "quaternion" ? Spacecraft::Attitude::Quaternion : Spacecraft::Attitude::Euler;
    const json& bodies = member(j, "bodies", "spacecraft");
    for (const json& jb : bodies) sc.bodies.push_back(readBody(jb, bodies));
    if (j.contains("environment") && j.at("environment").is_object()) {
      const json& e = j.at("environment");
      EnvironmentSpec& env = sc.environment;
      env.solarPressure = e.value("solar_pressure", false);
      env.solarPressureAt1AU = number(e, "solar_pressure_1au", "environment", 4.56e-6);
      env.shadow = e.value("shadow", true);
      env.drag = e.value("drag", false);
      env.coRotation = e.value("co_rotation", false);
      env.density = e.contains("density") && !e.at("density").is_null() ? number(e, "density", "environment", 0) : -1.0;
    }
    sc.thermal = j.value("thermal", false);
    sc.stressFree = j.value("thermal_strain", std::string("thesis")) == "stress_free";
    const std::string deploymentModel = j.value("deployment_model", std::string("material"));
    sc.thesisMassRate = deploymentModel.rfind("thesis", 0) == 0;
    sc.massRateScope = deploymentModel == "thesis_appendage"  ? Spacecraft::MassRateScope::Appendage
                       : deploymentModel == "thesis_flexible" ? Spacecraft::MassRateScope::Flexible
                                                               : Spacecraft::MassRateScope::System;
    if (j.contains("pointing") && j.at("pointing").is_object()) {
      const json& p = j.at("pointing");
      auto index = [&](const std::string& key) {
        const std::string name = member(p, key, "pointing").get<std::string>();
        for (std::size_t k = 0; k < sc.bodies.size(); ++k)
          if (sc.bodies[k].name == name) return static_cast<int>(k);
        throw std::invalid_argument("pointing." + key + " names no body (got " + name + ")");
      };
      sc.pointing.tip = index("tip");
      sc.pointing.base = index("base");
      sc.pointing.target = vector3(p, "target", "pointing");
      sc.pointing.fromCentreOfMass = p.value("origin", std::string("base")) == "centre_of_mass";
    }
    sc.validate();
    return sc;
  } catch (const json::exception& e) {
    throw std::invalid_argument(jsonPath + ": " + e.what());
  }
}

}  // namespace orbiflex
