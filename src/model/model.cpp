#include "snakesim/model/model.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace snakesim {

namespace {

// Value i of a "one for all, or one per link" list.
double perLink(const std::vector<double>& v, int i, const char* what, int n) {
  if (v.size() == 1) return v[0];
  if (static_cast<int>(v.size()) != n)
    throw std::invalid_argument(fmt::format("{}: expected 1 or {} values, got {}", what, n, v.size()));
  return v[i];
}

int addBody(Model& m, int parent, JointType type, const Transform2& X_tree, double gear,
            BodyKind kind, std::string name, double mass, const Vec2& com, double I_com) {
  m.parent.push_back(parent);
  m.joint_type.push_back(type);
  m.X_tree.push_back(X_tree);
  m.gear.push_back(gear);
  m.body_kind.push_back(kind);
  m.body_name.push_back(std::move(name));
  m.mass.push_back(mass);
  m.com.push_back(com);
  m.inertia_com.push_back(I_com);
  m.inertia.push_back(spatialInertia(mass, com, I_com));
  m.inertia_added.push_back(Mat3::Zero());
  m.nbody += 1;
  m.nv += 1;
  return m.nbody - 1;
}

}  // namespace

double Model::totalMass() const {
  double total = 0.0;
  for (double mi : mass) total += mi;
  return total;
}

double Model::totalLength() const {
  double total = 0.0;
  for (double li : link_length) total += li;
  return total;
}

void Model::validate() const {
  const auto n = static_cast<size_t>(nbody);
  if (parent.size() != n || joint_type.size() != n || X_tree.size() != n || gear.size() != n ||
      mass.size() != n || com.size() != n || inertia_com.size() != n || inertia.size() != n ||
      inertia_added.size() != n || body_kind.size() != n)
    throw std::invalid_argument("Model: per-body arrays differ in size from nbody");
  if (nv != nbody) throw std::invalid_argument("Model: nv must equal nbody (1 dof per body)");
  for (int i = 0; i < nbody; ++i) {
    if (parent[i] >= i) throw std::invalid_argument(fmt::format("Model: body {} has parent {} >= itself", i, parent[i]));
    if (mass[i] < 0.0 || inertia_com[i] < 0.0)
      throw std::invalid_argument(fmt::format("Model: body {} has negative mass or inertia", i));
  }
  if (nlink < 1 || static_cast<int>(link_body.size()) != nlink ||
      static_cast<int>(joint_dof.size()) != nlink - 1 || static_cast<int>(rotor_dof.size()) != nlink - 1)
    throw std::invalid_argument("Model: link arrays inconsistent with nlink");
}

Model buildSnake(const SnakeParams& p) {
  if (p.links < 1) throw std::invalid_argument(fmt::format("links must be >= 1, got {}", p.links));
  Model m;
  m.plane = p.plane;
  m.g = p.g;
  m.gravity = p.plane == Plane::kVertical ? Vec2(0.0, -p.g) : Vec2::Zero();
  // floating base: massless slides along world x and y
  addBody(m, -1, JointType::kSlideX, Transform2{}, 1.0, BodyKind::kVirtual, "base_x", 0.0, Vec2::Zero(), 0.0);
  addBody(m, 0, JointType::kSlideY, Transform2{}, 1.0, BodyKind::kVirtual, "base_y", 0.0, Vec2::Zero(), 0.0);
  m.nlink = p.links;
  int parent = 1;
  double parent_length = 0.0;
  for (int i = 0; i < p.links; ++i) {
    const double L = perLink(p.length, i, "length", p.links);
    const double mi = perLink(p.mass, i, "mass", p.links);
    if (!(L > 0.0)) throw std::invalid_argument(fmt::format("length of link {} must be > 0, got {}", i, L));
    if (!(mi > 0.0)) throw std::invalid_argument(fmt::format("mass of link {} must be > 0, got {}", i, mi));
    // uniform rod by default: J = m L^2 / 12 about the CoM
    const double J = p.inertia.empty() ? mi * L * L / 12.0 : perLink(p.inertia, i, "inertia", p.links);
    const double d = p.com_offset.empty() ? 0.5 * L : perLink(p.com_offset, i, "com_offset", p.links);
    if (!(J > 0.0)) throw std::invalid_argument(fmt::format("inertia of link {} must be > 0, got {}", i, J));
    // link 0 hangs on the base at its proximal (tail) end; link i on the distal end of link i-1
    const Transform2 X_tree = Transform2::make(0.0, Vec2(parent_length, 0.0));
    const int b = addBody(m, parent, JointType::kRevolute, X_tree, 1.0, BodyKind::kLink,
                          fmt::format("link{}", i), mi, Vec2(d, 0.0), J);
    m.link_body.push_back(b);
    m.link_length.push_back(L);
    if (i > 0) m.joint_dof.push_back(b);
    parent = b;
    parent_length = L;
  }
  m.rotor_dof.assign(m.nlink - 1, -1);
  m.validate();
  return m;
}

int addRotor(Model& model, int joint, double m_r, double J_r, double gear) {
  if (joint < 0 || joint >= model.njoint())
    throw std::invalid_argument(fmt::format("addRotor: joint {} out of range", joint));
  if (m_r < 0.0 || J_r < 0.0 || gear == 0.0)
    throw std::invalid_argument("addRotor: rotor mass and inertia must be >= 0 and gear != 0");
  // the rotor's stator rides on the proximal link of the joint, at the joint
  const int carrier = model.link_body[joint];
  const Transform2 X_tree = Transform2::make(0.0, Vec2(model.link_length[joint], 0.0));
  const int b = addBody(model, carrier, JointType::kRevolute, X_tree, gear, BodyKind::kRotor,
                        fmt::format("rotor{}", joint), m_r, Vec2::Zero(), J_r);
  model.rotor_dof[joint] = b;
  model.validate();
  return b;
}

void describe(Archive& a, SnakeParams& p) {
  a.integer("links", p.links, 2, 100000, {"", "number of links N (paper 002: 16; paper 004: 20)", ""});
  const int n = p.links;
  a.perItem("link_length", p.length, n, "link", "", Bound::kPositive, {"m", "link length l_i", ""});
  a.perItem("link_mass", p.mass, n, "link", "", Bound::kPositive, {"kg", "link mass m_i", ""});
  a.perItem("link_inertia", p.inertia, n, "link", "rod", Bound::kPositive,
            {"kg m^2", "rotational inertia about the link's CoM; rod = m l^2 / 12 (uniform rod)", ""});
  a.perItem("com_offset", p.com_offset, n, "link", "center", Bound::kNonNegative,
            {"m", "CoM distance from the link's proximal (tail-side) joint; center = l / 2", "paper 002 eqs 9-10 (d_i)"});
  enumeration(a, "plane", p.plane, {{"horizontal", Plane::kHorizontal}, {"vertical", Plane::kVertical}},
              {"", "horizontal: the XY plane, gravity only loads ground friction; vertical: the XZ plane, gravity in "
                   "the plane",
               ""});
  // the centre of mass lies on the link, between its joints
  auto at = [](const std::vector<double>& v, int i) { return v.size() == 1 ? v[0] : v[i]; };
  for (int i = 0; i < n && !p.com_offset.empty() && !p.length.empty(); ++i)
    if (at(p.com_offset, i) > at(p.length, i))
      a.fail("com_offset", fmt::format("{} m is beyond the end of link {} (length {} m)", at(p.com_offset, i), i + 1,
                                       at(p.length, i)));
}

}  // namespace snakesim
