#pragma once
// An ODE integrator for small dense systems: SUNDIALS CVODE behind a pimpl (no SUNDIALS type
// appears here). RAII: the CVODE memory, context, vector and solvers live and die with the object.
// Failures are not exceptions: advance() returns false and lastError() carries CVODE's message.
#include <Eigen/Core>

#include <functional>
#include <memory>
#include <string>

namespace torrt {

enum class IntegratorMethod {
  Adams,  ///< non-stiff (Adams-Moulton, fixed-point iteration: no Jacobian), the default
  Bdf,    ///< stiff (BDF, Newton with a dense finite-difference Jacobian)
};
std::string toString(IntegratorMethod m);
/// Parses "adams" / "bdf"; throws InvalidArgument naming `field` otherwise.
IntegratorMethod parseIntegratorMethod(const std::string& text, const std::string& field = "integrator");

struct IntegratorOptions {
  IntegratorMethod method = IntegratorMethod::Adams;
  double rel_tol = 1e-6;  ///< CVODE relative tolerance
  /// CVODE absolute tolerance (same for every component). 1e-6, not smaller: the body rates and
  /// quaternion components hover near zero, and 1e-8 there makes gusty flights take ~5 steps per
  /// tick instead of ~1 for no visible gain (7e-5 m from a 1e-10 reference over 60 s).
  double abs_tol = 1e-6;
  long max_steps = 10000;       ///< internal steps allowed per advance() call
  double initial_step_s = 0.0;  ///< first step after reset(); 0 = CVODE's own estimate
  double max_step_s = 0.0;      ///< 0 = unlimited
  void validate() const;        ///< throws InvalidArgument naming the bad field
};

class OdeIntegrator {
 public:
  /// ydot = f(t, y). Return false if the derivative cannot be evaluated (e.g. non-finite state):
  /// CVODE then retries with a smaller step and fails with a message if that does not help.
  using Rhs = std::function<bool(double t_s, const Eigen::VectorXd& y, Eigen::VectorXd& ydot)>;

  OdeIntegrator(int dimension, Rhs rhs, const IntegratorOptions& options);
  ~OdeIntegrator();
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;
  OdeIntegrator(OdeIntegrator&&) noexcept;
  OdeIntegrator& operator=(OdeIntegrator&&) noexcept;

  /// (Re)starts the integration at (t0, y0): CVodeReInit, so a discontinuous right-hand side
  /// (a new zero-order-hold input) never pollutes the multistep history.
  void reset(double t0_s, const Eigen::VectorXd& y0);
  /// Integrates to exactly t_out_s (CVodeSetStopTime: never past it). On success y holds the
  /// state at t_out_s. On failure returns false; y holds the last state reached, time() its time.
  bool advance(double t_out_s, Eigen::VectorXd& y);

  double time() const;
  const std::string& lastError() const;
  long steps() const;           ///< internal steps since construction
  long rhsEvaluations() const;  ///< right-hand-side calls since construction
  int dimension() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace torrt
