#pragma once
/// Dormand-Prince 5(4) with the FSAL property and standard step control
/// (Hairer, Norsett, Wanner, Solving ODEs I, sec. II.4 and II.5), on a plain
/// state vector. Shared by the multibody integrator (integrators/integrator.cpp)
/// and the control-oriented model (dynamics/control_oriented_001.cpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <Eigen/Core>

#include "snakesim/integrators/integrator.hpp"

namespace snakesim {

class DormandPrinceStepper {
 public:
  /// n: state size. Throws std::invalid_argument unless rtol, atol > 0.
  DormandPrinceStepper(const IntegratorParams& p, int n) : p_(p), h_(p.dt), xs_(n), err_(n) {
    for (auto& k : k_) k = Eigen::VectorXd::Zero(n);
    if (!(p.rtol > 0.0) || !(p.atol > 0.0)) throw std::invalid_argument("dormand_prince needs rtol > 0 and atol > 0");
  }

  /// One accepted step of x' = f(t, x), at most dt_max long, from (t, x) with
  /// k0 = f(t, x). f(t, x, k) writes the rate k; its last call is at the new
  /// state (FSAL), so whatever f leaves behind belongs to the new (t, x).
  /// Advances t and x and returns the step taken (s). Allocates nothing.
  template <class F>
  double step(F&& f, double& t, Eigen::VectorXd& x, const Eigen::VectorXd& k0, double dt_max) {
    static constexpr double c[7] = {0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0, 1.0};
    static constexpr double a[7][6] = {
        {},
        {1.0 / 5},
        {3.0 / 40, 9.0 / 40},
        {44.0 / 45, -56.0 / 15, 32.0 / 9},
        {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
        {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
        {35.0 / 384, 0.0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
    // error coefficients: 5th-order b minus embedded 4th-order b*
    static constexpr double e[7] = {71.0 / 57600, 0.0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200,
                                    22.0 / 525, -1.0 / 40};
    k_[0] = k0;
    for (;;) {
      const double h = std::min(h_, dt_max);
      if (h < p_.dt_min) throw std::runtime_error("dormand_prince: step size fell below dt_min");
      for (int s = 1; s < 7; ++s) {
        xs_ = x;
        for (int j = 0; j < s; ++j)
          if (a[s][j] != 0.0) xs_ += h * a[s][j] * k_[j];
        f(t + c[s] * h, xs_, k_[s]);
      }
      // stage 7 is at the 5th-order solution (FSAL); the error is x5 - x4
      err_.setZero();
      for (int s = 0; s < 7; ++s)
        if (e[s] != 0.0) err_ += h * e[s] * k_[s];
      // RMS of the error scaled by atol + rtol |x|
      double sum = 0.0;
      for (int i = 0; i < err_.size(); ++i) {
        const double sc = p_.atol + p_.rtol * std::max(std::abs(x[i]), std::abs(xs_[i]));
        sum += (err_[i] / sc) * (err_[i] / sc);
      }
      const double err = std::sqrt(sum / static_cast<double>(std::max<Eigen::Index>(1, err_.size())));
      const double factor = err > 0.0 ? std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0) : 5.0;
      if (err <= 1.0 && std::isfinite(err)) {
        x = xs_;
        t += h;
        if (h >= h_ || factor < 1.0) h_ = h * factor;  // a step cut short by dt_max keeps h_
        if (p_.dt_max > 0.0) h_ = std::min(h_, p_.dt_max);
        return h;
      }
      ++rejected_;
      h_ = h * (std::isfinite(err) ? std::max(0.2, factor) : 0.2);
    }
  }

  /// Steps rejected by the error control so far.
  long rejected() const { return rejected_; }

 private:
  IntegratorParams p_;
  double h_;
  Eigen::VectorXd xs_, err_;
  std::array<Eigen::VectorXd, 7> k_;
  long rejected_ = 0;
};

}  // namespace snakesim
