#include "snakesim/io/mjcf.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include "snakesim/actuators/series_elastic.hpp"
#include "snakesim/environment/contact.hpp"
#include "snakesim/environment/ground.hpp"
#include "snakesim/environment/hydrodynamics.hpp"
#include "snakesim/scenario/scenario.hpp"
#include "snakesim/io/writers.hpp"
#include "snakesim/control/adaptive_gait.hpp"
#include "snakesim/system/system.hpp"

namespace snakesim {

namespace {

// Relative tolerance of the right angles and equal sides of a rectangle.
constexpr double kRectangleTol = 1e-9;
// Half thickness of a terrain box across the plane of motion (m): wide
// enough that no contact geometry leaves it.
constexpr double kBoxHalfDepth = 0.5;
// Torsional and rolling coefficients of the contact pairs (unused with
// condim 3, which MuJoCo still wants written in full).
constexpr const char* kPairTorsionRolling = "0.005 0.0001 0.0001";
// Added-mass coefficient of ref. [2] used to recover a link's half width from
// mu_n = rho pi C_A a^2 (2l) (hydrodynamics.hpp).
constexpr double kAddedMassCoefficient = 1.0;

std::string num(double v) { return fmt::format("{}", v); }

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

// XML comments may not contain "--".
std::string commentSafe(std::string s) {
  for (size_t k = s.find("--"); k != std::string::npos; k = s.find("--", k)) s.replace(k, 2, "- -");
  return s;
}

double perLink(const std::vector<double>& v, int i, const char* what, int n) {
  if (v.size() == 1) return v[0];
  if (static_cast<int>(v.size()) != n)
    throw std::invalid_argument(fmt::format("writeMjcf: {}: expected 1 or {} values, got {}", what, n, v.size()));
  return v[i];
}

// Out-of-plane inertias (body x, y axes; z is the plane normal) of a link of
// mass m and in-plane inertia J about its CoM: those of a box with the
// capsule's cross-section 2r x 2r and the length that gives J, so MuJoCo's
// inertia box (its fluid model) has the link's width. When J is too small
// for such a box, ixx = iyy = J (MuJoCo's triangle inequality still holds).
std::pair<double, double> outOfPlaneInertia(double m, double J, double r) {
  const double w2 = 4.0 * r * r;          // cross-section side squared
  const double lx2 = 12.0 * J / m - w2;   // box length squared from J = m (lx^2 + w^2) / 12
  if (!(m > 0.0) || !(lx2 > 0.0)) return {J, J};
  return {m * (w2 + w2) / 12.0, m * (lx2 + w2) / 12.0};
}

// A rectangle (4 vertices, right angles) as a box, or false.
bool rectangleBox(const std::vector<Vec2>& v, MjcfBox& box) {
  if (v.size() != 4) return false;
  const Vec2 e0 = v[1] - v[0], e1 = v[2] - v[1], e2 = v[3] - v[2], e3 = v[0] - v[3];
  const double scale = std::max(e0.norm(), e1.norm());
  if (!(scale > 0.0)) return false;
  const double tol = kRectangleTol * scale;
  if ((e0 + e2).norm() > tol || (e1 + e3).norm() > tol) return false;  // a parallelogram
  if (std::abs(e0.dot(e1)) > tol * scale) return false;                // with a right angle
  box.center = 0.25 * (v[0] + v[1] + v[2] + v[3]);
  box.half_size = Vec2(0.5 * e0.norm(), 0.5 * e1.norm());
  box.angle = std::atan2(e0.y(), e0.x());
  return true;
}

}  // namespace

MjcfExport writeMjcf(const Model& model, const MjcfOptions& o) {
  model.validate();
  // snakesim's floating base: slide x (body 0), slide y (body 1), the tail link revolute (body 2)
  if (model.nbody < 3 || model.joint_type[0] != JointType::kSlideX || model.joint_type[1] != JointType::kSlideY ||
      model.parent[1] != 0 || model.joint_type[2] != JointType::kRevolute || model.parent[2] != 1 ||
      model.link_body.empty() || model.link_body[0] != 2)
    throw std::invalid_argument("writeMjcf: the model's base is not slide x, slide y, revolute tail link");
  for (int b = 0; b < 3; ++b)
    if (model.X_tree[b].r.norm() != 0.0 || model.X_tree[b].s != 0.0)
      throw std::invalid_argument("writeMjcf: the base joints must sit at the tail link's origin");
  for (int b = 3; b < model.nbody; ++b)
    if (model.joint_type[b] != JointType::kRevolute || model.body_kind[b] == BodyKind::kVirtual)
      throw std::invalid_argument(fmt::format("writeMjcf: body {} is not a revolute link or rotor", b));
  const int n = model.nlink;
  std::vector<int> link_of_body(model.nbody, -1), joint_of_rotor(model.nbody, -1);
  for (int i = 0; i < n; ++i) link_of_body[model.link_body[i]] = i;
  for (int j = 0; j < model.njoint(); ++j)
    if (model.rotor_dof[j] >= 0) joint_of_rotor[model.rotor_dof[j]] = j;
  std::vector<double> radius(n);
  for (int i = 0; i < n; ++i) {
    radius[i] = perLink(o.radius, i, "radius", n);
    if (!(radius[i] > 0.0)) throw std::invalid_argument(fmt::format("writeMjcf: radius of link {} must be > 0", i));
  }
  if (o.contact_points && !(o.point_radius > 0.0)) throw std::invalid_argument("writeMjcf: point_radius must be > 0");
  if (o.key_q.size() != o.key_v.size() || (o.key_q.size() != 0 && o.key_q.size() != model.nv))
    throw std::invalid_argument("writeMjcf: key_q and key_v must both be empty or of size nv");

  MjcfExport ex;
  ex.unsupported = o.unsupported;
  for (int b = 0; b < model.nbody; ++b)
    if (!model.inertia_added[b].isZero(0.0)) {
      ex.unsupported.push_back(
          "inertia the environment adds to the mass matrix (paper 001 eqs 6 and 10: added mass mu_n, added "
          "inertia lambda_1): MuJoCo's mass matrix holds the rigid bodies only");
      break;
    }
  ex.joint_name.assign(model.nv, "");
  ex.qpos_scale.assign(model.nv, 1.0);

  // joint order in MuJoCo (depth-first over bodies as written): snakesim dof, or -1 for base_z
  std::vector<int> mj_dof;
  std::vector<std::vector<int>> children(model.nbody);
  for (int b = 3; b < model.nbody; ++b) children[model.parent[b]].push_back(b);
  // a rotor is written before the next link, so the file reads link, rotor, link, ...
  for (auto& c : children)
    std::stable_sort(c.begin(), c.end(), [&](int a, int b) {
      return (model.body_kind[a] == BodyKind::kRotor) > (model.body_kind[b] == BodyKind::kRotor);
    });
  const bool vertical = model.plane == Plane::kVertical;
  const bool has_pairs = o.floor || !o.boxes.empty();

  fmt::memory_buffer x;
  auto out = std::back_inserter(x);
  // ---- header: what the file is and what it leaves out -------------------------
  fmt::format_to(out, "<mujoco model=\"{}\">\n", xmlEscape(o.name));
  const bool has_rotors = std::any_of(joint_of_rotor.begin(), joint_of_rotor.end(), [](int j) { return j >= 0; });
  fmt::format_to(out,
                 "  <!-- Written by snakesim {} (snakesim export mjcf; docs/mjcf.md) from a {}-link snake in the {} plane.\n"
                 "       Coordinates: snakesim q = (x, y, heading of the tail link, joint angles 1..{}{}) are the joints\n"
                 "       base_x, base_y, base_heading, joint1..joint{}{}; body \"plane\" carries the plane of motion.\n",
                 snakesimVersion(), n, vertical ? "vertical (world XZ)" : "horizontal (world XY)", n - 1,
                 has_rotors ? ", rotor angles beta_i" : "", n - 1, has_rotors ? ", rotor<i> = gear * beta_i" : "");
  if (ex.unsupported.empty()) {
    fmt::format_to(out, "       Everything of the source is expressed in this file.\n");
  } else {
    fmt::format_to(out, "       NOT EXPRESSIBLE IN MuJoCo, not in this file:\n");
    for (const auto& u : ex.unsupported) fmt::format_to(out, "         - {}\n", commentSafe(u));
  }
  fmt::format_to(out, "  -->\n");
  fmt::format_to(out, "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n");
  fmt::format_to(out, "  <option timestep=\"{}\" integrator=\"{}\" gravity=\"0 0 {}\"", num(o.timestep),
                 o.integrator == MjcfOptions::Integrator::kRK4 ? "RK4" : "Euler", num(-model.g));
  if (o.fluid) {
    // the current, plane coordinates -> world (vertical plane: plane y is world z)
    const double wx = o.current.x(), wy = vertical ? 0.0 : o.current.y(), wz = vertical ? o.current.y() : 0.0;
    fmt::format_to(out, " density=\"{}\" viscosity=\"{}\" wind=\"{} {} {}\"", num(o.density), num(o.viscosity), num(wx),
                   num(wy), num(wz));
  }
  fmt::format_to(out, "/>\n");
  if (o.fluid)
    fmt::format_to(out,
                   "  <!-- Water: MuJoCo's inertia-box fluid model (option density, viscosity, wind = current). This is\n"
                   "       NOT paper 001's law (eqs 5-10: linear and quadratic drag per axis, fluid torques, added mass). -->\n");
  fmt::format_to(out, "  <default><geom contype=\"0\" conaffinity=\"0\"/></default>\n");

  // ---- bodies --------------------------------------------------------------------
  fmt::format_to(out, "  <worldbody>\n");
  if (o.floor) fmt::format_to(out, "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\"/>\n");
  // plane of motion: identity, or +90 deg about world x (plane y = world z, plane normal = -world y)
  fmt::format_to(out, "    <body name=\"plane\" quat=\"{}\">\n",
                 vertical ? fmt::format("{} {} 0 0", num(std::sqrt(0.5)), num(std::sqrt(0.5))) : "1 0 0 0");
  for (size_t k = 0; k < o.boxes.size(); ++k) {
    const MjcfBox& bx = o.boxes[k];
    fmt::format_to(out, "      <geom name=\"terrain{}\" type=\"box\" pos=\"{} {} 0\" quat=\"{} 0 0 {}\" size=\"{} {} {}\"/>\n", k,
                   num(bx.center.x()), num(bx.center.y()), num(std::cos(0.5 * bx.angle)), num(std::sin(0.5 * bx.angle)),
                   num(bx.half_size.x()), num(bx.half_size.y()), num(kBoxHalfDepth));
  }
  std::vector<std::string> contact_geoms;  // of the links, paired with the floor / the boxes
  std::vector<std::string> capsules;
  // recursive writer of body b and its subtree
  auto write_body = [&](auto&& self, int b, const std::string& indent) -> void {
    const bool is_link = link_of_body[b] >= 0;
    const Transform2& X = model.X_tree[b];
    double pz = 0.0;
    if (b == 2 && o.floor) pz = radius[0];  // resting on the floor at base_z = 0
    fmt::format_to(out, "{}<body name=\"{}\" pos=\"{} {} {}\"", indent, xmlEscape(model.body_name[b]), num(X.r.x()),
                   num(X.r.y()), num(pz));
    if (X.s != 0.0) {
      const double a = X.angle();
      fmt::format_to(out, " quat=\"{} 0 0 {}\"", num(std::cos(0.5 * a)), num(std::sin(0.5 * a)));
    }
    fmt::format_to(out, ">\n");
    const std::string in = indent + "  ";
    // joints
    if (b == 2) {
      fmt::format_to(out, "{}<joint name=\"base_x\" type=\"slide\" axis=\"1 0 0\"/>\n", in);
      fmt::format_to(out, "{}<joint name=\"base_y\" type=\"slide\" axis=\"0 1 0\"/>\n", in);
      mj_dof.push_back(0);
      mj_dof.push_back(1);
      ex.joint_name[0] = "base_x";
      ex.joint_name[1] = "base_y";
      if (o.floor) {
        fmt::format_to(out, "{}<joint name=\"base_z\" type=\"slide\" axis=\"0 0 1\"/>\n", in);
        mj_dof.push_back(-1);
        ex.normal_slide = "base_z";
      }
    }
    std::string jname;
    if (b == 2) jname = "base_heading";
    else if (is_link) jname = fmt::format("joint{}", link_of_body[b]);      // joint i between links i-1 and i
    else jname = fmt::format("rotor{}", joint_of_rotor[b] + 1);             // rotor of joint i (1-based)
    fmt::format_to(out, "{}<joint name=\"{}\" type=\"hinge\" axis=\"0 0 1\"/>\n", in, jname);
    mj_dof.push_back(b);
    ex.joint_name[b] = jname;
    ex.qpos_scale[b] = model.gear[b];  // MuJoCo's hinge angle = gear * snakesim's coordinate
    // inertia: mass, CoM and in-plane inertia are snakesim's
    const double m = model.mass[b], J = model.inertia_com[b];
    const auto [ixx, iyy] = is_link ? outOfPlaneInertia(m, J, radius[link_of_body[b]]) : std::pair{J, J};
    fmt::format_to(out, "{}<inertial pos=\"{} {} 0\" mass=\"{}\" diaginertia=\"{} {} {}\"/>\n", in, num(model.com[b].x()),
                   num(model.com[b].y()), num(m), num(ixx), num(iyy), num(J));
    if (is_link) {
      const int i = link_of_body[b];
      const double L = model.link_length[i];
      const std::string cap = fmt::format("capsule{}", i);
      capsules.push_back(cap);
      fmt::format_to(out, "{}<geom name=\"{}\" type=\"capsule\" fromto=\"0 0 0 {} 0 0\" size=\"{}\"/>\n", in, cap, num(L),
                     num(radius[i]));
      if (o.contact_points) {
        // paper 000's 2N+1 points: the tail tip, then each link's centre and distal end
        std::vector<double> xs;
        if (i == 0) xs.push_back(0.0);
        xs.push_back(0.5 * L);
        xs.push_back(L);
        for (double px : xs) {
          const std::string pt = fmt::format("point{}", contact_geoms.size());
          contact_geoms.push_back(pt);
          fmt::format_to(out, "{}<geom name=\"{}\" type=\"sphere\" pos=\"{} 0 0\" size=\"{}\"/>\n", in, pt, num(px),
                         num(o.point_radius));
        }
      }
    }
    for (int c : children[b]) self(self, c, in);
    fmt::format_to(out, "{}</body>\n", indent);
  };
  write_body(write_body, 2, "      ");
  fmt::format_to(out, "    </body>\n  </worldbody>\n");

  // ---- contact pairs: only these collide ------------------------------------------
  if (has_pairs) {
    fmt::format_to(out, "  <contact>\n");
    if (o.floor)
      for (const auto& cap : capsules)
        fmt::format_to(out, "    <pair geom1=\"floor\" geom2=\"{}\" condim=\"3\" friction=\"{} {} {}\"/>\n", cap,
                       num(o.mu_t), num(o.mu_n), kPairTorsionRolling);
    const std::vector<std::string>& against_boxes = o.contact_points ? contact_geoms : capsules;
    for (size_t k = 0; k < o.boxes.size(); ++k)
      for (const auto& g : against_boxes)
        fmt::format_to(out, "    <pair geom1=\"terrain{}\" geom2=\"{}\" condim=\"3\" friction=\"{} {} {}\"/>\n", k, g,
                       num(o.terrain_mu), num(o.terrain_mu), kPairTorsionRolling);
    fmt::format_to(out, "  </contact>\n");
  }

  // ---- series elastic springs: tendon length beta - phi ------------------------------
  std::vector<std::string> tendons;
  for (int j = 0; j < model.njoint(); ++j) {
    const int r = model.rotor_dof[j];
    if (r < 0 || o.spring_stiffness.empty()) continue;
    const double K = perLink(o.spring_stiffness, j, "spring_stiffness", model.njoint());
    const double c = o.spring_damping.empty() ? 0.0 : perLink(o.spring_damping, j, "spring_damping", model.njoint());
    // paper 000 eq 21: energy K (beta - phi)^2 / 2; length = (1/gear) rotor angle - phi
    tendons.push_back(fmt::format(
        "    <fixed name=\"spring{}\" stiffness=\"{}\" damping=\"{}\">\n      <joint joint=\"{}\" coef=\"{}\"/>\n"
        "      <joint joint=\"{}\" coef=\"-1\"/>\n    </fixed>\n",
        j + 1, num(K), num(c), ex.joint_name[r], num(1.0 / model.gear[r]), ex.joint_name[model.joint_dof[j]]));
  }
  if (!tendons.empty()) {
    fmt::format_to(out, "  <tendon>\n");
    for (const auto& t : tendons) fmt::format_to(out, "{}", t);
    fmt::format_to(out, "  </tendon>\n");
  }

  // ---- motors: ctrl = snakesim's generalised force on the actuated dof (N m) ----------
  fmt::format_to(out, "  <actuator>\n");
  const std::string limit =
      o.ctrl_limit > 0.0 ? fmt::format("ctrllimited=\"true\" ctrlrange=\"{} {}\"", num(-o.ctrl_limit), num(o.ctrl_limit))
                         : std::string("ctrllimited=\"false\"");
  for (int j = 0; j < model.njoint(); ++j) {
    const int d = model.actuatorDof(j);
    fmt::format_to(out, "    <motor name=\"motor{}\" joint=\"{}\" gear=\"{}\" {}/>\n", j + 1, ex.joint_name[d],
                   num(1.0 / model.gear[d]), limit);
  }
  fmt::format_to(out, "  </actuator>\n");

  // ---- initial state ---------------------------------------------------------------------
  if (o.key_q.size() == model.nv) {
    std::string qpos, qvel;
    for (int d : mj_dof) {
      const double q = d < 0 ? 0.0 : ex.qpos_scale[d] * o.key_q[d];
      const double v = d < 0 ? 0.0 : ex.qpos_scale[d] * o.key_v[d];
      qpos += (qpos.empty() ? "" : " ") + num(q);
      qvel += (qvel.empty() ? "" : " ") + num(v);
    }
    fmt::format_to(out, "  <keyframe>\n    <key name=\"initial\" time=\"0\" qpos=\"{}\" qvel=\"{}\"/>\n  </keyframe>\n", qpos,
                   qvel);
  }
  fmt::format_to(out, "</mujoco>\n");
  ex.xml = fmt::to_string(x);
  return ex;
}

MjcfOptions mjcfOptions(const System& system, const Data& initial) {
  const Model& model = system.model();
  MjcfOptions o;
  const bool vertical = model.plane == Plane::kVertical;
  for (const auto& e : system.elements()) {
    if (const auto* g = dynamic_cast<const GroundFriction*>(e.get())) {
      if (vertical) {
        o.unsupported.push_back("ground friction of the horizontal plane in a vertical-plane model: not written");
        continue;
      }
      if (const auto* v = std::get_if<ViscousFriction>(&g->law())) {
        o.unsupported.push_back(fmt::format(
            "viscous ground friction (paper 002 eq 16, c_t = {} 1/s, c_n = {} 1/s): MuJoCo has no "
            "velocity-proportional ground friction; no floor is written",
            num(v->c_t), num(v->c_n)));
        continue;
      }
      o.floor = true;
      double v_c = 0.0;
      if (const auto* c = std::get_if<CoulombFriction>(&g->law())) {
        o.mu_t = c->mu_t;
        o.mu_n = c->mu_n;
        v_c = c->v_c;
        if (c->per_component)
          o.unsupported.push_back(
              "per-axis saturation of paper 002 eq 15 (|f_t| <= mu_t N and |f_n| <= mu_n N separately): MuJoCo's "
              "friction cone couples the two axes");
      } else if (const auto* s = std::get_if<StaticCoulombFriction>(&g->law())) {
        o.mu_t = s->mu_t;
        o.mu_n = s->mu_n;
        v_c = s->v_reg;
        o.unsupported.push_back(fmt::format(
            "static-to-dynamic friction transition of paper 004 eq 4 (f_static_t = {} N, f_static_n = {} N, "
            "l_t = {} m, l_n = {} m): the pairs carry the dynamic coefficients only, and MuJoCo's contacts stick up "
            "to the same mu",
            num(s->f_s_t), num(s->f_s_n), num(s->l_t), num(s->l_n)));
      }
      o.unsupported.push_back(fmt::format(
          "Coulomb friction linear in the slip below v_threshold = {} m/s (paper 002 eq 15) with normal load m g "
          "at each link's CoM: MuJoCo's friction is a soft contact constraint at the capsule-floor contacts",
          num(v_c)));
    } else if (const auto* t = dynamic_cast<const TerrainContact*>(e.get())) {
      const ContactParams& p = t->params();
      const auto polys = t->terrain().polygonVertices();
      for (size_t k = 0; k < polys.size(); ++k) {
        MjcfBox bx;
        if (rectangleBox(polys[k], bx)) o.boxes.push_back(bx);
        else
          o.unsupported.push_back(
              fmt::format("terrain polygon {} ({} vertices) is not a rectangle: not written", k, polys[k].size()));
      }
      o.terrain_mu = p.mu;
      if (p.mode == ContactParams::Mode::kPoints2N1) {
        o.contact_points = true;
        if (p.radius > 0.0) o.point_radius = p.radius;
        else
          o.unsupported.push_back(fmt::format(
              "contact at the 2N+1 points themselves (radius 0): written as spheres of radius {} m", num(o.point_radius)));
      } else {
        o.radius = {p.radius};
      }
      o.unsupported.push_back(fmt::format(
          "terrain contact law of paper 000 eqs 29-30 (spring k = {} N/m, damper d = {} N s/m, Coulomb mu = {} "
          "regularised below v_reg = {} m/s): MuJoCo's soft contact (default solref, solimp) with friction mu",
          num(p.k), num(p.c), num(p.mu), num(p.v_reg)));
    } else if (const auto* h = dynamic_cast<const Hydrodynamics*>(e.get())) {
      o.fluid = true;
      o.current = h->params().current;
      // the link's half width a from mu_n = rho pi C_A a^2 (2l) (ref. [2] of paper 001, C_A = 1)
      std::vector<double> r(model.nlink);
      for (int i = 0; i < model.nlink; ++i) {
        const double mu_n = h->link(i).mu_n;
        r[i] = mu_n > 0.0
                   ? std::sqrt(mu_n / (o.density * std::numbers::pi * kAddedMassCoefficient * model.link_length[i]))
                   : MjcfOptions{}.radius[0];
      }
      o.radius = r;
      o.unsupported.push_back(
          "paper 001's fluid law (eqs 5-10: linear and quadratic drag c_t, c_n, c_t2, c_n2 per link axis, fluid "
          "torques lambda_2, lambda_3, the added-mass force and its current term): replaced by MuJoCo's "
          "inertia-box fluid model (density 1000 kg/m^3, viscosity 0.0009 Pa s, wind = current)");
    } else if (const auto* s = dynamic_cast<const SeriesElasticSpring*>(e.get())) {
      for (int j = 0; j < model.njoint(); ++j) {
        o.spring_stiffness.push_back(s->stiffness(j));
        o.spring_damping.push_back(s->damping(j));
      }
    } else {
      o.unsupported.push_back(fmt::format("force element '{}': no MJCF equivalent; not written", e->name()));
    }
  }
  // the control stage: MuJoCo's motors take the torques as ctrl
  const ComponentSpec& cs = system.controllerSpec();
  double lim = 0.0;
  std::string gains;
  auto take = [&](const auto* p) {
    if (!p) return;
    gains = fmt::format(" (kp = {}, kd = {})", num(p->kp), num(p->kd));
    lim = p->tau_limit;
  };
  take(std::any_cast<ComputedTorqueControl>(&cs.params));
  take(std::any_cast<PdTorqueControl>(&cs.params));
  take(std::any_cast<MotorPdControl>(&cs.params));
  if (const auto* a = std::any_cast<AdaptivePedalControl>(&cs.params)) take(&a->motor);
  if (const auto* ol = std::any_cast<OpenLoopControl>(&cs.params)) lim = ol->tau_limit;
  o.ctrl_limit = lim;
  o.unsupported.push_back(fmt::format(
      "gait '{}' and controller '{}'{}: not in MJCF; motor<i> takes snakesim's torque of joint i as ctrl (N m){}",
      system.gait().type(), system.controller().type(), gains,
      lim > 0.0 ? fmt::format(", limited to +-{} N m", num(lim)) : ""));
  o.key_q = initial.q;
  o.key_v = initial.v;
  return o;
}

MjcfExport exportMjcf(const Scenario& sc) {
  const auto system = buildSystem(sc);
  const Data data = initialData(sc, *system);
  MjcfOptions o = mjcfOptions(*system, data);
  o.name = sc.name;
  o.timestep = sc.integrator.dt;
  switch (sc.integrator.type) {
    case IntegratorParams::Type::kRK4: o.integrator = MjcfOptions::Integrator::kRK4; break;
    case IntegratorParams::Type::kSemiImplicitEuler: o.integrator = MjcfOptions::Integrator::kEuler; break;
    default:
      o.integrator = MjcfOptions::Integrator::kRK4;
      o.unsupported.push_back(fmt::format(
          "integrator {} (rtol = {}, atol = {}): MuJoCo steps at a fixed timestep; written as RK4 at dt = {} s",
          integratorName(sc.integrator.type), num(sc.integrator.rtol), num(sc.integrator.atol), num(sc.integrator.dt)));
  }
  if (sc.water.control_oriented)
    o.unsupported.insert(o.unsupported.begin(),
                         "model: control_oriented (paper 001 eqs 14-21) is not a multibody model: the file holds "
                         "the robot's rigid chain only, in vacuum, without the control-oriented water law");
  return writeMjcf(system->model(), o);
}

void saveMjcf(const MjcfExport& ex, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
  f << ex.xml;
  f.flush();
  if (!f) throw std::runtime_error(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
}

}  // namespace snakesim
