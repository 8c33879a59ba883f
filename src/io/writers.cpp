#include "snakesim/io/writers.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

namespace snakesim {

namespace {

using ojson = nlohmann::ordered_json;

// A number for JSON: non-finite values have no JSON form, so null.
ojson jnum(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }

ojson jvec(const Vec2& v) { return ojson::array({jnum(v.x()), jnum(v.y())}); }

// A scalar of the resolved tree as JSON: integers and numbers as numbers,
// everything else as text (the loader wrote numbers in shortest form).
ojson scalarJson(const std::string& s) {
  if (s.empty()) return s;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v) || std::isspace(static_cast<unsigned char>(s[0]))) return s;
  if (s.find_first_of(".eE") == std::string::npos && std::abs(v) < 9.0e15) return static_cast<long long>(v);
  return v;
}

ojson yamlToJson(const YAML::Node& n, bool text_only) {
  if (!n.IsDefined() || n.IsNull()) return nullptr;
  if (n.IsScalar()) return text_only ? ojson(n.Scalar()) : scalarJson(n.Scalar());
  if (n.IsSequence()) {
    ojson a = ojson::array();
    for (const auto& e : n) a.push_back(yamlToJson(e, false));
    return a;
  }
  ojson o = ojson::object();
  for (auto it = n.begin(); it != n.end(); ++it) o[it->first.Scalar()] = yamlToJson(it->second, false);
  return o;
}

}  // namespace

std::string snakesimVersion() {
#ifdef SNAKESIM_VERSION
  return SNAKESIM_VERSION;
#else
  return "0.1.0";
#endif
}

void writeFileAtomic(const std::string& path, const std::string& content) {
  static std::atomic<unsigned long> counter{0};
  const std::filesystem::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    std::filesystem::create_directories(target.parent_path(), ec);
    if (ec) throw std::runtime_error(fmt::format("{}: cannot create the folder: {}", path, ec.message()));
  }
  // write a temporary file next to the target, flush it to disk, then rename
  const std::string tmp = fmt::format("{}.tmp.{}.{}", path, static_cast<long>(::getpid()), counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("{}: cannot write: {}", path, std::strerror(errno)));
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t w = ::write(fd, content.data() + done, content.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error(fmt::format("{}: cannot write: {}", path, why));
    }
    done += static_cast<size_t>(w);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error(fmt::format("{}: cannot write: {}", path, why));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error(fmt::format("{}: cannot write: {}", path, why));
  }
}

std::string formatNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void writeTrajectoryCsv(const std::string& path, const Table& table) {
  const size_t nc = table.columns.size();
  if (nc == 0 ? !table.values.empty() : table.values.size() % nc != 0)
    throw std::invalid_argument(fmt::format("{}: table of {} values does not fill rows of {} columns", path,
                                            table.values.size(), nc));
  fmt::memory_buffer buf;
  // header, then one row per sample at full precision
  for (size_t c = 0; c < nc; ++c) fmt::format_to(std::back_inserter(buf), "{}{}", c ? "," : "", csvField(table.columns[c]));
  buf.push_back('\n');
  for (size_t r = 0; r < table.rows(); ++r) {
    for (size_t c = 0; c < nc; ++c) {
      if (c) buf.push_back(',');
      const double v = table.at(r, c);
      if (std::isfinite(v)) fmt::format_to(std::back_inserter(buf), "{}", v);
      else fmt::format_to(std::back_inserter(buf), "{}", formatNumber(v));
    }
    buf.push_back('\n');
  }
  writeFileAtomic(path, fmt::to_string(buf));
}

ojson metricsJson(const Metrics& m) {
  // the one metric list (metrics/metrics.hpp), with the CoM and direction
  // vectors after forward_distance_m
  ojson j = ojson::object();
  for (const auto& [name, value] : metricValues(m)) {
    if (name == "gait_cycles") j[name] = m.gait_cycles;
    else if (name == "self_intersection_events" && m.self_intersection_events) j[name] = *m.self_intersection_events;
    else if (name == "self_intersecting" && m.self_intersection_events) j[name] = *m.self_intersection_events > 0 ? 1 : 0;
    else if (name == "climbed") j[name] = std::isnan(value) ? ojson(nullptr) : ojson(value == 1.0);
    else j[name] = jnum(value);
    if (name == "forward_distance_m") {
      j["com_start_m"] = jvec(m.com_start_m);
      j["com_end_m"] = jvec(m.com_end_m);
      j["forward_direction"] = jvec(m.forward_direction);
    }
  }
  return j;
}

ojson scenarioJson(const Scenario& scenario) {
  ojson j = ojson::object();
  const YAML::Node& r = scenario.resolved;
  if (!r.IsDefined() || !r.IsMap()) return j;
  // name and description are text even when they look like numbers
  for (auto it = r.begin(); it != r.end(); ++it) {
    const std::string key = it->first.Scalar();
    j[key] = yamlToJson(it->second, key == "name" || key == "description");
  }
  return j;
}

ojson summaryJson(const Scenario& scenario, const System& system, const RunResult& result) {
  const Model& model = system.model();
  ojson j = ojson::object();
  j["snakesim_version"] = snakesimVersion();
  j["scenario_name"] = scenario.name;
  j["scenario_file"] = scenario.file;
  j["completed"] = result.completed;
  j["failure"] = result.failure;
  j["failure_time_s"] = result.completed ? ojson(nullptr) : jnum(result.failure_time);
  // a run that stopped early has no metrics: what its states gave before the
  // failure are numbers of a diverging state (1e9 m/s, 1e20 J), not results;
  // they are kept apart in "metrics_before_failure", each metric null in
  // "metrics" with the reason in "metrics_null"
  const ojson measured = metricsJson(result.metrics);
  ojson why = ojson::object();
  if (!result.completed) {
    ojson none = ojson::object();
    for (const auto& [name, v] : measured.items()) {
      none[name] = nullptr;
      why[name] = fmt::format("the run stopped at t = {} s ({}); see metrics_before_failure",
                              formatNumber(result.failure_time), result.failure);
    }
    j["metrics"] = none;
    j["metrics_before_failure"] = measured;
    j["metrics_null"] = why;
  } else {
    j["metrics"] = measured;
    // a metric that is not finite is null in "metrics"; here is why
    for (const auto& [name, v] : numericMetrics(result.metrics)) {
      if ((name == "average_power_cycles_W" && !result.metrics.average_power_cycles_W) ||
          (name == "power_last_cycle_W" && !result.metrics.power_last_cycle_W)) {
        why[name] = "no whole gait cycle in the run";
        continue;
      }
      if (name.rfind("self_intersect", 0) == 0 && !result.metrics.self_intersection_events) {
        why[name] = "not checked: this model has no link geometry (control_oriented)";
        continue;
      }
      if (std::isfinite(v)) continue;
      // the stair metrics (paper 000 sec. 4.2): why they are null
      const bool stair_metric = name == "climbed" || name == "climb_time_s" || name == "stuck_time_s" ||
                                name == "climbing_speed_m_per_s";
      if (stair_metric) {
        const Metrics& mm = result.metrics;
        const StairRule rule;
        if (std::isnan(mm.climbed)) why[name] = "no stair in the terrain";
        else if (name == "climb_time_s" || name == "climbing_speed_m_per_s")
          why[name] = std::isnan(mm.stuck_time_s)
                          ? "did not get over the stair (tail not past its far edge) by the end of the run"
                          : fmt::format("did not get over the stair: stuck from t = {} s (CoM x advanced under "
                                        "{} m in {} s)", formatNumber(mm.stuck_time_s),
                                        formatNumber(rule.stall_advance_m), formatNumber(rule.stall_window_s));
        else if (name == "stuck_time_s")
          why[name] = fmt::format("never stalled (CoM x advanced over {} m within every {} s)",
                                  formatNumber(rule.stall_advance_m), formatNumber(rule.stall_window_s));
        continue;
      }
      why[name] = fmt::format("not finite ({}) over the run to t = {} s", formatNumber(v),
                              formatNumber(result.metrics.duration_s));
    }
    for (const auto& [name, v] : {std::pair{"com_start_m", result.metrics.com_start_m},
                                  std::pair{"com_end_m", result.metrics.com_end_m},
                                  std::pair{"forward_direction", result.metrics.forward_direction}})
      if (!v.allFinite()) why[name] = "not finite (an entry is null)";
    if (!why.empty()) j["metrics_null"] = why;
  }
  // the model as built: what a plot needs to draw the links
  ojson lengths = ojson::array(), masses = ojson::array(), inertias = ojson::array(), coms = ojson::array();
  double link_mass = 0.0;
  for (int i = 0; i < model.nlink; ++i) {
    const int b = model.link_body[i];
    lengths.push_back(model.link_length[i]);
    masses.push_back(model.mass[b]);
    inertias.push_back(model.inertia_com[b]);
    coms.push_back(model.com[b].x());
    link_mass += model.mass[b];
  }
  j["model"] = {{"plane", model.plane == Plane::kVertical ? "vertical" : "horizontal"},
                {"links", model.nlink},
                {"link_length_m", lengths},
                {"link_mass_kg", masses},
                {"link_inertia_kg_m2", inertias},
                {"com_offset_m", coms},
                {"total_mass_kg", link_mass},
                {"total_length_m", model.totalLength()},
                {"gravity_m_per_s2", model.g}};
  // the terrain polygons for the report (empty when off)
  ojson polys = ojson::array();
  if (scenario.terrain.enabled)
    for (const auto& P : Terrain(terrainPolygons(scenario.terrain)).polygonVertices()) {
      ojson poly = ojson::array();
      for (const auto& v : P) poly.push_back({v.x(), v.y()});
      polys.push_back(poly);
    }
  j["terrain"] = {{"polygons", polys}};
  // lines the force elements draw (muscles), for the report's animation; links 1-based as in the columns
  ojson drawn = ojson::array();
  for (const auto& e : system.elements())
    for (const DrawnLine& l : e->drawnLines(model))
      drawn.push_back({{"element", e->name()},
                       {"name", l.name},
                       {"link_a", l.link_a + 1},
                       {"point_a_m", {l.point_a.x(), l.point_a.y()}},
                       {"link_b", l.link_b + 1},
                       {"point_b_m", {l.point_b.x(), l.point_b.y()}},
                       {"value_column", l.value_column},
                       {"value_label", l.value_label},
                       {"value_range", {l.value_min, l.value_max}}});
  if (!drawn.empty()) j["drawn_lines"] = drawn;
  ojson integ = {{"method", integratorName(scenario.integrator.type)},
                 {"dt_s", scenario.integrator.dt},
                 {"steps", result.steps},
                 {"step_min_s", result.step_min_s},
                 {"step_max_s", result.step_max_s},
                 {"evaluations", result.evaluations},
                 {"rejected", result.rejected}};
  if (scenario.integrator.type == IntegratorParams::Type::kDormandPrince) {
    integ["rtol"] = scenario.integrator.rtol;
    integ["atol"] = scenario.integrator.atol;
  }
  j["integrator"] = integ;
  j["trajectory_rows"] = result.trajectory.rows();
  j["wall_time_s"] = jnum(result.wall_time_s);
  j["scenario"] = scenarioJson(scenario);
  j["scenario_yaml"] = resolvedYaml(scenario);
  return j;
}

void writeSummaryJson(const std::string& path, const Scenario& scenario, const System& system,
                      const RunResult& result) {
  writeFileAtomic(path, summaryJson(scenario, system, result).dump(2) + "\n");
}

}  // namespace snakesim
