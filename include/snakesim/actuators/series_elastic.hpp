#pragma once
/// Series elastic actuators (paper 000 eqs 11-23, 31; STYLE.md sec. 8).
///
/// Per joint j (between link j and link j+1, link 0 the tail): a rotor body
/// of mass m_r at the joint and inertia J_r about its axis, hung on the
/// proximal link (its stator carrier), with its own coordinate beta_j, the
/// motor OUTPUT angle (the rotor angle relative to its stator divided by the
/// gear ratio n; the rotor spins at n beta_j' relative to the carrier), and a
/// torsional spring K (beta_j - phi_j) between the motor output and the link
/// joint angle phi_j.
///
/// Input convention (documented decision). A motor torque tau_m acts between
/// stator and rotor; its virtual work is tau_m * delta(n beta) = (n tau_m)
/// delta(beta), so the generalised force on the beta coordinate is
/// U = n tau_m, the output-side torque. Paper 000 eq 18 puts its control
/// input U directly on the beta rows (B = [0; U]), so the paper's U is this
/// output-side torque, and eq 33's gains (30, 15) are in N m/rad and
/// N m s/rad on the output side. Controllers in snakesim write U to
/// data.qfrc_actuator[model.rotor_dof[j]]; motorTorqueToGeneralised() converts
/// a rotor-side motor torque.
///
/// Sign conventions against the paper: paper alpha_j = theta_j - theta_{j+1}
/// = -phi_j (ours), paper beta_j = -beta_j (ours) with the rotor rate
/// theta_r = theta_l - n beta_paper = theta_l + n beta_ours (paper 000 eq 17,
/// L = [C_1, -P]); the spring energy (beta - alpha)^2 K / 2 (eq 21) and the
/// spring torque Q_e = K (alpha - beta)_paper = K (beta - phi)_ours are the
/// same numbers in both conventions.
#include <string>
#include <vector>

#include "snakesim/environment/force_element.hpp"
#include "snakesim/schema/schema.hpp"

namespace snakesim {

struct SeriesElasticParams {
  static constexpr const char* kTag = "series_elastic";
  double rotor_mass = 0.02;      ///< kg, at the joint (paper 000: 0.02 kg)
  double rotor_inertia = 2.5e-7; ///< kg m^2 about the rotor axis (paper 000 leaves it out)
  double gear = 255.0;           ///< n > 0 (paper 000: 255)
  double stiffness = 5.0;        ///< K, N m/rad (paper 000 leaves it out)
  double damping = 0.0;          ///< optional spring damping, N m s/rad (paper 000: none)
};

/// Scenario keys (robot.actuators with type: series_elastic).
void describe(Archive& a, SeriesElasticParams& p);

/// Adds one rotor per joint (addRotor: mass at the joint, inertia J_r, gear n),
/// so model.rotor_dof[j] is beta_j's dof. Throws std::invalid_argument for
/// gear <= 0, negative mass/inertia, or a model that already has rotors.
void addSeriesElasticActuators(Model& model, const SeriesElasticParams& p);

/// Generalised force on the beta coordinate for a rotor-side motor torque
/// tau_m (N m): n tau_m (virtual work through the gear).
inline double motorTorqueToGeneralised(double tau_m, double gear) { return gear * tau_m; }

/// Spring torque of joint j, K (beta_j - phi_j) (N m): the torque the SEA
/// applies to the link joint, in the sense of phi_j; equals paper 000's
/// Q^e_j (eq 35, first N-1 rows of K_T q, eq 23). Needs only data.q.
double springTorque(const Model& model, const Data& data, int joint, double K);

/// The torsional springs of the SEAs (paper 000 eqs 21-23): adds
/// +K (beta - phi) + c (beta' - phi') to qfrc_passive of the link joint and
/// the opposite to the rotor dof. Output columns spring_tau_<i>_Nm (i = 1..n-1)
/// and beta_<i>_rad.
class SeriesElasticSpring final : public ForceElement {
 public:
  /// stiffness and damping: one value for all joints, or one per joint.
  SeriesElasticSpring(std::vector<double> stiffness, std::vector<double> damping = {0.0});
  std::string name() const override { return "series_elastic_spring"; }
  void apply(const Model& model, Data& data, int act_offset) const override;
  void outputColumns(const Model& model, std::vector<std::string>& names) const override;
  void outputValues(const Model& model, const Data& data, int act_offset, std::vector<double>& out) const override;

  double stiffness(int joint) const;
  double damping(int joint) const;
  /// Measured spring torque of joint j (N m), the controller's sensor (Q^e_j).
  double torque(const Model& model, const Data& data, int joint) const;
  /// Spring potential energy sum K (beta - phi)^2 / 2 (J), paper 000 eq 21.
  double potentialEnergy(const Model& model, const Data& data) const;
  /// The sensor "spring_torque": channel j is torque(model, data, j).
  std::vector<std::string> sensors() const override { return {"spring_torque"}; }
  double sensorValue(const Model& model, const Data& data, int, int channel) const override {
    return torque(model, data, channel);
  }

 private:
  std::vector<double> K_, c_;
};

}  // namespace snakesim
