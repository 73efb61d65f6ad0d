// SUNDIALS CVODE (6.x API) behind the OdeIntegrator pimpl. SUNDIALS stays in this file.
#include "torrt/sim/integrator.hpp"

#include "torrt/core/error.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>

namespace torrt {

namespace {

/// CVodeGetReturnFlagName returns a malloc'ed string the caller owns.
std::string flagName(long flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string out = name ? name : "CV_UNKNOWN";
  std::free(name);
  return out;
}

}  // namespace

std::string toString(IntegratorMethod m) { return m == IntegratorMethod::Adams ? "adams" : "bdf"; }

IntegratorMethod parseIntegratorMethod(const std::string& text, const std::string& field) {
  if (text == "adams") return IntegratorMethod::Adams;
  if (text == "bdf") return IntegratorMethod::Bdf;
  throw InvalidArgument(field + ": expected adams or bdf, got '" + text + "'");
}

void IntegratorOptions::validate() const {
  if (!(rel_tol >= 0.0) || !std::isfinite(rel_tol))
    throw InvalidArgument("IntegratorOptions: rel_tol must be >= 0, got " + std::to_string(rel_tol));
  if (!(abs_tol >= 0.0) || !std::isfinite(abs_tol))
    throw InvalidArgument("IntegratorOptions: abs_tol must be >= 0, got " + std::to_string(abs_tol));
  if (rel_tol == 0.0 && abs_tol == 0.0)
    throw InvalidArgument("IntegratorOptions: rel_tol and abs_tol cannot both be 0");
  if (max_steps <= 0)
    throw InvalidArgument("IntegratorOptions: max_steps must be positive, got " + std::to_string(max_steps));
  if (!(initial_step_s >= 0.0) || !(max_step_s >= 0.0))
    throw InvalidArgument("IntegratorOptions: initial_step_s and max_step_s must be >= 0");
}

struct OdeIntegrator::Impl {
  int n = 0;
  Rhs rhs;
  IntegratorOptions options;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* cvode = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;
  Eigen::VectorXd y_buf, ydot_buf;
  std::string error;       // last CVODE message (from the error handler)
  std::string last_error;  // what lastError() reports
  long steps_before = 0;   // counters accumulated over reinitialisations
  long rhs_before = 0;
  double t = 0.0;

  ~Impl() {
    if (cvode) CVodeFree(&cvode);
    if (NLS) SUNNonlinSolFree(NLS);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  static int rhsCallback(realtype t_s, N_Vector y_in, N_Vector ydot, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    const double* yd = N_VGetArrayPointer(y_in);
    for (int i = 0; i < self->n; ++i) self->y_buf[i] = yd[i];
    bool ok = false;
    try {
      ok = self->rhs(t_s, self->y_buf, self->ydot_buf);
    } catch (...) {
      return -1;  // unrecoverable: never let an exception cross the C library
    }
    if (!ok || !self->ydot_buf.allFinite()) return 1;  // recoverable: CVODE retries with a smaller step
    double* out = N_VGetArrayPointer(ydot);
    for (int i = 0; i < self->n; ++i) out[i] = self->ydot_buf[i];
    return 0;
  }

  static void errorHandler(int error_code, const char* module, const char* function, char* msg, void* eh_data) {
    auto* self = static_cast<Impl*>(eh_data);
    self->error = std::string(module ? module : "CVODE") + "/" + (function ? function : "?") + " (" +
                  flagName(error_code) + "): " + (msg ? msg : "");
  }

  void check(int flag, const char* what) const {
    if (flag < 0) throw Error(std::string("CVODE setup failed in ") + what + ": " + flagName(flag));
  }
};

OdeIntegrator::OdeIntegrator(int dimension, Rhs rhs, const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (dimension <= 0)
    throw InvalidArgument("OdeIntegrator: dimension must be positive, got " + std::to_string(dimension));
  if (!rhs) throw InvalidArgument("OdeIntegrator: rhs must be callable");
  options.validate();
  Impl& m = *impl_;
  m.n = dimension;
  m.rhs = std::move(rhs);
  m.options = options;
  m.y_buf = Eigen::VectorXd::Zero(dimension);
  m.ydot_buf = Eigen::VectorXd::Zero(dimension);
  if (SUNContext_Create(nullptr, &m.ctx) != 0) throw Error("CVODE setup failed: SUNContext_Create");
  m.y = N_VNew_Serial(dimension, m.ctx);
  if (!m.y) throw Error("CVODE setup failed: N_VNew_Serial");
  N_VConst(0.0, m.y);
  m.cvode = CVodeCreate(options.method == IntegratorMethod::Adams ? CV_ADAMS : CV_BDF, m.ctx);
  if (!m.cvode) throw Error("CVODE setup failed: CVodeCreate");
  m.check(CVodeSetErrHandlerFn(m.cvode, &Impl::errorHandler, &m), "CVodeSetErrHandlerFn");
  m.check(CVodeInit(m.cvode, &Impl::rhsCallback, 0.0, m.y), "CVodeInit");
  m.check(CVodeSetUserData(m.cvode, &m), "CVodeSetUserData");
  m.check(CVodeSStolerances(m.cvode, options.rel_tol, options.abs_tol), "CVodeSStolerances");
  m.check(CVodeSetMaxNumSteps(m.cvode, options.max_steps), "CVodeSetMaxNumSteps");
  if (options.max_step_s > 0.0) m.check(CVodeSetMaxStep(m.cvode, options.max_step_s), "CVodeSetMaxStep");
  if (options.method == IntegratorMethod::Adams) {
    // Non-stiff: fixed-point iteration needs no Jacobian (13 states, cheap right-hand side).
    m.NLS = SUNNonlinSol_FixedPoint(m.y, 0, m.ctx);
    if (!m.NLS) throw Error("CVODE setup failed: SUNNonlinSol_FixedPoint");
    m.check(CVodeSetNonlinearSolver(m.cvode, m.NLS), "CVodeSetNonlinearSolver");
  } else {
    m.A = SUNDenseMatrix(dimension, dimension, m.ctx);
    m.LS = SUNLinSol_Dense(m.y, m.A, m.ctx);
    if (!m.A || !m.LS) throw Error("CVODE setup failed: dense linear solver");
    m.check(CVodeSetLinearSolver(m.cvode, m.LS, m.A), "CVodeSetLinearSolver");
  }
}

OdeIntegrator::~OdeIntegrator() = default;
OdeIntegrator::OdeIntegrator(OdeIntegrator&&) noexcept = default;
OdeIntegrator& OdeIntegrator::operator=(OdeIntegrator&&) noexcept = default;

void OdeIntegrator::reset(double t0_s, const Eigen::VectorXd& y0) {
  Impl& m = *impl_;
  if (y0.size() != m.n)
    throw InvalidArgument("OdeIntegrator::reset: state has " + std::to_string(y0.size()) + " entries, expected " +
                          std::to_string(m.n));
  long nst = 0, nfe = 0;
  CVodeGetNumSteps(m.cvode, &nst);
  CVodeGetNumRhsEvals(m.cvode, &nfe);
  m.steps_before += nst;
  m.rhs_before += nfe;
  double* yd = N_VGetArrayPointer(m.y);
  for (int i = 0; i < m.n; ++i) yd[i] = y0[i];
  m.check(CVodeReInit(m.cvode, t0_s, m.y), "CVodeReInit");
  if (m.options.initial_step_s > 0.0) m.check(CVodeSetInitStep(m.cvode, m.options.initial_step_s), "CVodeSetInitStep");
  m.t = t0_s;
}

bool OdeIntegrator::advance(double t_out_s, Eigen::VectorXd& y) {
  Impl& m = *impl_;
  y.resize(m.n);
  if (t_out_s == m.t) {
    const double* yd = N_VGetArrayPointer(m.y);
    for (int i = 0; i < m.n; ++i) y[i] = yd[i];
    return true;
  }
  m.error.clear();
  int flag = CVodeSetStopTime(m.cvode, t_out_s);
  realtype t_reached = m.t;
  if (flag >= 0) flag = CVode(m.cvode, t_out_s, m.y, &t_reached, CV_NORMAL);
  const double* yd = N_VGetArrayPointer(m.y);
  for (int i = 0; i < m.n; ++i) y[i] = yd[i];
  if (flag < 0) {
    CVodeGetCurrentTime(m.cvode, &t_reached);
    m.t = t_reached;
    m.last_error = m.error.empty() ? "CVODE failed: " + flagName(flag) : m.error;
    return false;
  }
  m.t = t_reached;
  return true;
}

double OdeIntegrator::time() const { return impl_->t; }
const std::string& OdeIntegrator::lastError() const { return impl_->last_error; }
int OdeIntegrator::dimension() const { return impl_->n; }

long OdeIntegrator::steps() const {
  long nst = 0;
  CVodeGetNumSteps(impl_->cvode, &nst);
  return impl_->steps_before + nst;
}

long OdeIntegrator::rhsEvaluations() const {
  long nfe = 0;
  CVodeGetNumRhsEvals(impl_->cvode, &nfe);
  return impl_->rhs_before + nfe;
}

}  // namespace torrt
