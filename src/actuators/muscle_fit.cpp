#include "snakesim/actuators/muscle_fit.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace snakesim {

namespace {

constexpr double kMmPerM = 1e3;
constexpr double kKpaPerPa = 1e-3;
constexpr int kMinRows = 5;
/// Two forces are one isotonic level when they differ by less than this (relative).
constexpr double kSameForceRel = 1e-9;
/// Distinct pressures inside a level differ by more than this in ln P.
constexpr double kSameLnP = 1e-12;
constexpr int kMaxIterations = 200;
constexpr double kStepTol = 1e-12;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(trim(f));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// ordinary least squares y = p0 + p1 x with standard errors (NaN without residual dof)
struct Line {
  double intercept, slope, se_intercept, se_slope;
};
Line fitLine(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0.0, sxy = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  Line l;
  l.slope = sxy / sxx;
  l.intercept = my - l.slope * mx;
  if (x.size() > 2) {
    double ssr = 0.0;
    for (size_t i = 0; i < x.size(); ++i) {
      const double r = y[i] - l.intercept - l.slope * x[i];
      ssr += r * r;
    }
    const double s2 = ssr / (n - 2.0);
    l.se_slope = std::sqrt(s2 / sxx);
    l.se_intercept = std::sqrt(s2 * (1.0 / n + mx * mx / sxx));
  } else {
    l.se_slope = l.se_intercept = kNaN;
  }
  return l;
}

// residual statistics of eq 37 over all rows
void forceErrors(const MuscleData& data, MuscleFitEstimate& e) {
  double ssr = 0.0, fmin = std::numeric_limits<double>::infinity(), fmax = -fmin;
  for (const auto& s : data.samples) {
    const double r = s.force_N - muscleForceUnclamped(e.model, s.length_m, s.pressure_Pa);
    ssr += r * r;
    fmin = std::min(fmin, s.force_N);
    fmax = std::max(fmax, s.force_N);
  }
  e.rmse_N = std::sqrt(ssr / static_cast<double>(data.samples.size()));
  e.nrmse = fmax > fmin ? e.rmse_N / (fmax - fmin) : kNaN;
}

Eigen::Vector4d params(const MuscleForceModel& m) { return {m.a, m.b, m.c, m.d}; }
MuscleForceModel withParams(const Eigen::Vector4d& p) {
  MuscleForceModel m;
  m.a = p[0];
  m.b = p[1];
  m.c = p[2];
  m.d = p[3];
  return m;
}

// residuals F_i - F(L_i, P_i; p) and their Jacobian d r / d p; false where a - c ln P <= 0
bool residuals(const MuscleData& data, const Eigen::Vector4d& p, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
  for (size_t i = 0; i < data.samples.size(); ++i) {
    const auto& s = data.samples[i];
    const double lnL = std::log(s.length_m * kMmPerM), lnP = std::log(s.pressure_Pa * kKpaPerPa);
    // paper 003 eq 37: F = N / D, N = ln L - b + d ln P, D = a - c ln P
    const double N = lnL - p[1] + p[3] * lnP, D = p[0] - p[2] * lnP;
    if (!(D > 0.0)) return false;
    const double F = N / D;
    r[i] = s.force_N - F;
    if (J) {
      // d r / d (a, b, c, d) = -dF/d(.)
      (*J)(i, 0) = F / D;
      (*J)(i, 1) = 1.0 / D;
      (*J)(i, 2) = -F * lnP / D;
      (*J)(i, 3) = -lnP / D;
    }
  }
  return true;
}

}  // namespace

MuscleData parseMuscleCsv(const std::string& text, const std::string& file) {
  MuscleData out;
  out.file = file;
  std::stringstream ss(text);
  std::string line;
  int lineno = 0;
  const char* names[3] = {"force_N", "pressure_Pa", "length_m"};
  int col[3] = {-1, -1, -1};
  int header_line = 0;
  size_t width = 0;
  while (std::getline(ss, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto fields = splitCsv(t);
    if (header_line == 0) {
      header_line = lineno;
      width = fields.size();
      for (size_t k = 0; k < fields.size(); ++k)
        for (int c = 0; c < 3; ++c)
          if (fields[k] == names[c]) col[c] = static_cast<int>(k);
      for (int c = 0; c < 3; ++c)
        if (col[c] < 0)
          throw MuscleFitError(fmt::format("{}:{}: {}: missing column (the header needs force_N, pressure_Pa, length_m)",
                                           file, lineno, names[c]));
      continue;
    }
    for (int c = 0; c < 3; ++c)
      if (col[c] >= static_cast<int>(fields.size()))
        throw MuscleFitError(fmt::format("{}:{}: {}: missing value ({} fields, the header has {})", file, lineno,
                                         names[c], fields.size(), width));
    double v[3];
    for (int c = 0; c < 3; ++c) {
      const std::string& f = fields[col[c]];
      size_t used = 0;
      try {
        v[c] = std::stod(f, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != f.size() || !std::isfinite(v[c]))
        throw MuscleFitError(fmt::format("{}:{}: {}: not a finite number: '{}'", file, lineno, names[c], f));
    }
    if (!(v[0] >= 0.0))
      throw MuscleFitError(fmt::format("{}:{}: force_N: must be >= 0 (a muscle only pulls), got {}", file, lineno, v[0]));
    if (!(v[1] > 0.0))
      throw MuscleFitError(fmt::format(
          "{}:{}: pressure_Pa: must be > 0 (paper 003 eq 34 takes ln P), got {}", file, lineno, v[1]));
    if (!(v[2] > 0.0))
      throw MuscleFitError(fmt::format("{}:{}: length_m: must be > 0, got {}", file, lineno, v[2]));
    out.samples.push_back({v[0], v[1], v[2], lineno});
  }
  if (header_line == 0) throw MuscleFitError(fmt::format("{}: no header line (force_N, pressure_Pa, length_m)", file));
  if (static_cast<int>(out.samples.size()) < kMinRows)
    throw MuscleFitError(fmt::format("{}: {} data rows, the fit of a, b, c, d needs at least {}", file,
                                     out.samples.size(), kMinRows));
  return out;
}

MuscleData readMuscleCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MuscleFitError(fmt::format("{}: cannot read the file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return parseMuscleCsv(ss.str(), path);
}

MuscleFitResult fitMuscleModel(const MuscleData& data) {
  MuscleFitResult res;
  res.rows = static_cast<int>(data.samples.size());
  // stage 1 (paper 003 eq 34): rows grouped by force, one line ln L = ln m - n ln P per level
  std::vector<int> order(data.samples.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(),
            [&](int i, int j) { return data.samples[i].force_N < data.samples[j].force_N; });
  for (size_t k = 0; k < order.size();) {
    const double F0 = data.samples[order[k]].force_N;
    size_t e = k;
    std::vector<double> x, y;
    while (e < order.size() &&
           std::abs(data.samples[order[e]].force_N - F0) <= kSameForceRel * std::max(1.0, std::abs(F0))) {
      const auto& s = data.samples[order[e]];
      x.push_back(std::log(s.pressure_Pa * kKpaPerPa));
      y.push_back(std::log(s.length_m * kMmPerM));
      ++e;
    }
    const auto [mn, mx] = std::minmax_element(x.begin(), x.end());
    if (x.size() >= 2 && *mx - *mn > kSameLnP) {
      const Line l = fitLine(x, y);
      res.levels.push_back({F0, l.intercept, -l.slope, static_cast<int>(x.size())});
    }
    k = e;
  }
  if (res.levels.size() < 2)
    throw MuscleFitError(fmt::format(
        "{}: {} force level(s) with >= 2 distinct pressures; the two-stage fit (paper 003 eqs 35-36) needs isotonic "
        "rows at >= 2 forces",
        data.file, res.levels.size()));
  // stage 2 (paper 003 eqs 35-36): ln m = a F + b, n = c F + d
  std::vector<double> Fk, lnm, nk;
  for (const auto& l : res.levels) {
    Fk.push_back(l.force_N);
    lnm.push_back(l.ln_m);
    nk.push_back(l.n);
  }
  const Line lm = fitLine(Fk, lnm), ln = fitLine(Fk, nk);
  auto& ts = res.two_stage;
  ts.model.a = lm.slope;
  ts.model.b = lm.intercept;
  ts.model.c = ln.slope;
  ts.model.d = ln.intercept;
  ts.se_a = lm.se_slope;
  ts.se_b = lm.se_intercept;
  ts.se_c = ln.se_slope;
  ts.se_d = ln.se_intercept;
  forceErrors(data, ts);

  // nonlinear least squares on F (paper 003 eq 37), Levenberg-Marquardt from the two-stage values
  const int n = res.rows;
  Eigen::Vector4d p = params(ts.model);
  Eigen::VectorXd r(n), r_try(n);
  Eigen::MatrixXd J(n, 4);
  auto& nl = res.nonlinear;
  nl.converged = false;
  if (!residuals(data, p, r, &J))
    throw MuscleFitError(fmt::format(
        "{}: the two-stage coefficients make a - c ln P <= 0 at some row; eq 37 cannot be fitted from there", data.file));
  double cost = r.squaredNorm(), lambda = 1e-3;
  for (nl.iterations = 1; nl.iterations <= kMaxIterations; ++nl.iterations) {
    const Eigen::Matrix4d JtJ = J.transpose() * J;
    const Eigen::Vector4d g = J.transpose() * r;
    bool accepted = false;
    Eigen::Vector4d step = Eigen::Vector4d::Zero();
    for (int tries = 0; tries < 30 && !accepted; ++tries) {
      Eigen::Matrix4d Aug = JtJ;
      for (int k = 0; k < 4; ++k) Aug(k, k) += lambda * std::max(JtJ(k, k), 1e-300);
      // Gauss-Newton step on r(p + step) ~ r + J step
      step = -Aug.ldlt().solve(g);
      const Eigen::Vector4d p_try = p + step;
      if (step.allFinite() && residuals(data, p_try, r_try, nullptr) && r_try.squaredNorm() <= cost) {
        p = p_try;
        cost = r_try.squaredNorm();
        lambda = std::max(lambda * 0.3, 1e-12);
        accepted = true;
      } else {
        lambda *= 10.0;
      }
    }
    residuals(data, p, r, &J);
    // no decrease even with a tiny step (at the minimum to rounding), or a negligible step: done
    if (!accepted || step.norm() <= kStepTol * (p.norm() + kStepTol)) {
      nl.converged = true;
      break;
    }
  }
  nl.model = withParams(p);
  const Eigen::Matrix4d JtJ = J.transpose() * J;
  Eigen::FullPivLU<Eigen::Matrix4d> lu(JtJ);
  if (!lu.isInvertible())
    throw MuscleFitError(fmt::format("{}: the data do not determine a, b, c, d (singular normal equations of eq 37)",
                                     data.file));
  if (n > 4) {
    const Eigen::Matrix4d cov = (cost / (n - 4)) * lu.inverse();
    nl.se_a = std::sqrt(cov(0, 0));
    nl.se_b = std::sqrt(cov(1, 1));
    nl.se_c = std::sqrt(cov(2, 2));
    nl.se_d = std::sqrt(cov(3, 3));
  }
  forceErrors(data, nl);
  return res;
}

void writeMuscleFit(const MuscleData& data, const MuscleFitResult& fit, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const auto est = [](const MuscleFitEstimate& e) {
    nlohmann::json j;
    j["a_per_N"] = e.model.a;
    j["b"] = e.model.b;
    j["c_per_N"] = e.model.c;
    j["d"] = e.model.d;
    j["se"] = {{"a", e.se_a}, {"b", e.se_b}, {"c", e.se_c}, {"d", e.se_d}};
    j["rmse_N"] = e.rmse_N;
    j["nrmse"] = e.nrmse;
    return j;
  };
  nlohmann::json j;
  j["source"] = data.file;
  j["rows"] = fit.rows;
  j["units"] = "natural logarithms of L in mm and P in kPa (paper 003 eqs 34-37)";
  j["nrmse_definition"] = "RMSE of force over (max - min) of the measured forces";
  j["two_stage"] = est(fit.two_stage);
  j["nonlinear"] = est(fit.nonlinear);
  j["nonlinear"]["iterations"] = fit.nonlinear.iterations;
  j["nonlinear"]["converged"] = fit.nonlinear.converged;
  for (const auto& l : fit.levels) j["levels"].push_back({{"force_N", l.force_N}, {"ln_m", l.ln_m}, {"n", l.n}, {"rows", l.rows}});
  const std::string jp = dir + "/muscle_fit.json";
  std::ofstream jf(jp);
  if (!jf) throw std::runtime_error(fmt::format("{}: cannot write", jp));
  jf << j.dump(2) << "\n";
  const std::string cp = dir + "/muscle_fit.csv";
  std::ofstream cf(cp);
  if (!cf) throw std::runtime_error(fmt::format("{}: cannot write", cp));
  cf << "force_N,pressure_Pa,length_m,force_two_stage_N,force_nonlinear_N\n";
  for (const auto& s : data.samples)
    cf << fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", s.force_N, s.pressure_Pa, s.length_m,
                      muscleForceUnclamped(fit.two_stage.model, s.length_m, s.pressure_Pa),
                      muscleForceUnclamped(fit.nonlinear.model, s.length_m, s.pressure_Pa));
}

MuscleFitResult fitMuscleFile(const std::string& csv_path, const std::string& out_dir) {
  const MuscleData data = readMuscleCsv(csv_path);
  const MuscleFitResult fit = fitMuscleModel(data);
  writeMuscleFit(data, fit, out_dir);
  return fit;
}

}  // namespace snakesim
