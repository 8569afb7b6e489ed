#include "railvib/vehicle_track/time_integration.hpp"
#include "railvib/common/timing.hpp"

#include <fmt/format.h>
#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "eigen_vector_ops.hpp"
#include "railvib/common/errors.hpp"

namespace railvib::vehicle_track {

std::string IntegrationSummary::brief_report() const {
  return fmt::format(
      "{} steps (max {:.3g} s, at the defect {:.3g} s, last {:.3g} s), {} residuals, {} Jacobians, {} "
      "Newton iterations, {} error-test and {} convergence failures, {:.3f} s wall",
      steps, max_step_s, defect_max_step_s, last_step_s, residual_evaluations, jacobian_evaluations,
      nonlinear_iterations, error_test_failures, convergence_failures, wall_time_s);
}

double StepLimits::limit_s(double t0, double t1) const {
  for (const auto& [begin, end] : defect_windows_s) {
    if (t1 >= begin && t0 <= end) return defect_s;
  }
  return default_s;
}

StepLimits step_limits(const CoupledSystem& system, const IntegrationOptions& options) {
  StepLimits limits;
  const double speed = system.has_vehicle() ? system.vehicle().speed_m_per_s : 0.0;
  limits.default_s = 1e-3;
  if (speed > 0.0)
    limits.default_s = std::min(limits.default_s, system.track().model().sleeper_spacing_m / (20.0 * speed));
  if (options.max_step_s > 0.0) limits.default_s = options.max_step_s;
  limits.defect_s = limits.default_s;
  const RailProfile* profile = system.has_vehicle() ? &system.profile() : nullptr;
  if (profile && speed > 0.0 && std::isfinite(profile->shortest_feature_m())) {
    // Four steps across the shortest feature, from one feature length before the defect to
    // one after it, for each wheel.
    const double feature = profile->shortest_feature_m();
    limits.defect_s = std::min(limits.default_s, feature / (4.0 * speed));
    for (int w = 0; w < 2; ++w) {
      const double x0 = system.wheel_x_m(w, 0.0);
      limits.defect_windows_s.emplace_back((profile->start_x_m() - feature - x0) / speed,
                                           (profile->end_x_m() + feature - x0) / speed);
    }
  }
  return limits;
}

namespace {

// ---- RAII for the SUNDIALS handles ---------------------------------------------------------

struct ContextDeleter {
  void operator()(SUNContext* c) const {
    SUNContext_Free(c);
    delete c;
  }
};
struct VectorDeleter {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(_generic_SUNMatrix* m) const { SUNMatDestroy(m); }
};
struct SolverDeleter {
  void operator()(_generic_SUNLinearSolver* s) const { SUNLinSolFree(s); }
};
struct IdaDeleter {
  void operator()(void* mem) const { IDAFree(&mem); }
};

/// IDA's name of a return flag (IDAGetReturnFlagName allocates it with malloc).
std::string flag_name(int flag) {
  char* name = IDAGetReturnFlagName(flag);
  std::string result = name ? name : "unknown flag";
  std::free(name);
  return result;
}

void check(int flag, const char* function) {
  if (flag < 0) throw NumericalError(fmt::format("{} failed: {} ({})", function, flag_name(flag), flag));
}

/// Jacobian values as A + c_j B plus contact terms, on a fixed CSC pattern.
struct JacobianTemplate {
  SparseMatrix a;  // [[0, −I], [K, C]]
  SparseMatrix b;  // [[I, 0], [0, M]]
  int n = 0;

  [[nodiscard]] long index(int row, int col) const {
    const int* begin = a.innerIndexPtr() + a.outerIndexPtr()[col];
    const int* end = a.innerIndexPtr() + a.outerIndexPtr()[col + 1];
    const int* it = std::lower_bound(begin, end, row);
    RAILVIB_VERIFY(it != end && *it == row, "entry outside the Jacobian pattern");
    return it - a.innerIndexPtr();
  }
};

JacobianTemplate make_jacobian_template(const CoupledSystem& system, double t_end) {
  const int n = system.dof_count();
  std::vector<Eigen::Triplet<double>> a, b;
  auto add_pattern = [&](int row, int col) {  // the same (row, col) set in both matrices
    a.emplace_back(row, col, 0.0);
    b.emplace_back(row, col, 0.0);
  };
  auto add_block = [&](const SparseMatrix& m, int row0, int col0, std::vector<Eigen::Triplet<double>>& to) {
    for (int col = 0; col < m.outerSize(); ++col) {
      for (SparseMatrix::InnerIterator it(m, col); it; ++it) {
        add_pattern(row0 + static_cast<int>(it.row()), col0 + col);
        to.emplace_back(row0 + static_cast<int>(it.row()), col0 + col, it.value());
      }
    }
  };
  for (int i = 0; i < n; ++i) {
    add_pattern(i, i);
    add_pattern(i, n + i);
    b.emplace_back(i, i, 1.0);
    a.emplace_back(i, n + i, -1.0);
  }
  add_block(system.stiffness(), n, 0, a);
  add_block(system.damping(), n, n, a);
  add_block(system.mass(), n, n, b);
  system.for_each_contact_pattern_entry(t_end, [&](int row, int col) { add_pattern(n + row, col); });
  system.for_each_contact_stiffness(0.0, Eigen::VectorXd::Zero(n),
                                    [&](int row, int col, double) { add_pattern(n + row, col); });
  JacobianTemplate t;
  t.n = n;
  t.a.resize(2 * n, 2 * n);
  t.b.resize(2 * n, 2 * n);
  t.a.setFromTriplets(a.begin(), a.end());
  t.b.setFromTriplets(b.begin(), b.end());
  t.a.makeCompressed();
  t.b.makeCompressed();
  RAILVIB_VERIFY(t.a.nonZeros() == t.b.nonZeros(), "Jacobian templates differ in pattern");
  return t;
}

/// What IDA's callbacks need.
struct Problem {
  const CoupledSystem* system = nullptr;
  JacobianTemplate jacobian;
  Eigen::VectorXd force;  // work vector
};

int residual_callback(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* user_data) {
  auto& p = *static_cast<Problem*>(user_data);
  const int n = p.system->dof_count();
  const Eigen::Map<const Eigen::VectorXd> q(N_VGetArrayPointer(y), n);
  const Eigen::Map<const Eigen::VectorXd> v(N_VGetArrayPointer(y) + n, n);
  const Eigen::Map<const Eigen::VectorXd> qd(N_VGetArrayPointer(yp), n);
  const Eigen::Map<const Eigen::VectorXd> vd(N_VGetArrayPointer(yp) + n, n);
  Eigen::Map<Eigen::VectorXd> r1(N_VGetArrayPointer(r), n);
  Eigen::Map<Eigen::VectorXd> r2(N_VGetArrayPointer(r) + n, n);
  try {
    p.system->external_forces(t, q, p.force);
  } catch (const std::exception&) {
    return -1;  // unrecoverable: a wheel off the rail
  }
  r1 = qd - v;
  r2.noalias() = p.system->mass() * vd;
  r2.noalias() += p.system->damping() * v;
  r2.noalias() += p.system->stiffness() * q;
  r2 -= p.force;
  return 0;
}

int jacobian_callback(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector, N_Vector, SUNMatrix jac,
                      void* user_data, N_Vector, N_Vector, N_Vector) {
  auto& p = *static_cast<Problem*>(user_data);
  const JacobianTemplate& tpl = p.jacobian;
  const int n = p.system->dof_count();
  sunindextype* col_ptr = SUNSparseMatrix_IndexPointers(jac);
  sunindextype* row_idx = SUNSparseMatrix_IndexValues(jac);
  sunrealtype* values = SUNSparseMatrix_Data(jac);
  const long nnz = tpl.a.nonZeros();
  for (int c = 0; c <= 2 * n; ++c) col_ptr[c] = tpl.a.outerIndexPtr()[c];
  for (long i = 0; i < nnz; ++i) {
    row_idx[i] = tpl.a.innerIndexPtr()[i];
    values[i] = tpl.a.valuePtr()[i] + cj * tpl.b.valuePtr()[i];
  }
  const Eigen::Map<const Eigen::VectorXd> q(N_VGetArrayPointer(y), n);
  try {
    p.system->for_each_contact_stiffness(
        t, q, [&](int row, int col, double value) { values[tpl.index(n + row, col)] += value; });
  } catch (const std::exception&) {
    return -1;
  }
  return 0;
}

/// Velocities of the quasi-static response to the moving loads, (q_s(+ε) − q_s(−ε)) / 2ε.
Eigen::VectorXd quasi_static_velocity(const CoupledSystem& system, double speed_m_per_s) {
  if (!system.has_vehicle() || speed_m_per_s <= 0.0) return Eigen::VectorXd::Zero(system.dof_count());
  const double epsilon_s = 1e-3 * system.track().element_length_m() / speed_m_per_s;
  return (system.static_equilibrium(epsilon_s) - system.static_equilibrium(-epsilon_s)) / (2.0 * epsilon_s);
}

}  // namespace

IntegrationSummary integrate(const CoupledSystem& system, const IntegrationOptions& options,
                             const StepLimits& limits, const OutputObserver& observer,
                             const Eigen::VectorXd* initial_q, const Eigen::VectorXd* initial_v) {
  const auto wall_start = std::chrono::steady_clock::now();
  const int n = system.dof_count();
  Problem problem;
  problem.system = &system;
  problem.jacobian = make_jacobian_template(system, options.duration_s);
  problem.force = Eigen::VectorXd::Zero(n);

  // Initial state: static equilibrium, quasi-static velocities, consistent accelerations.
  Eigen::VectorXd q0 = initial_q ? *initial_q : system.static_equilibrium(0.0);
  Eigen::VectorXd v0 = initial_v ? *initial_v
                       : options.quasi_static_start
                           ? quasi_static_velocity(system, system.vehicle().speed_m_per_s)
                           : Eigen::VectorXd::Zero(n);
  Eigen::VectorXd f(n);
  system.external_forces(0.0, q0, f);
  Eigen::SimplicialLDLT<SparseMatrix> mass_solver(system.mass());
  if (mass_solver.info() != Eigen::Success) throw NumericalError("the mass matrix is not positive definite");
  Eigen::VectorXd a0 = mass_solver.solve(f - system.damping() * v0 - system.stiffness() * q0);

  auto context = std::unique_ptr<SUNContext, ContextDeleter>(new SUNContext);
  if (SUNContext_Create(nullptr, context.get()) != 0) throw NumericalError("SUNContext_Create failed");
  SUNContext ctx = *context;
  std::unique_ptr<_generic_N_Vector, VectorDeleter> y(N_VNew_Serial(2 * n, ctx));
  std::unique_ptr<_generic_N_Vector, VectorDeleter> yp(N_VNew_Serial(2 * n, ctx));
  std::unique_ptr<_generic_N_Vector, VectorDeleter> atol(N_VNew_Serial(2 * n, ctx));
  if (!y || !yp || !atol) throw NumericalError("N_VNew_Serial failed (out of memory?)");
  for (N_Vector v : {y.get(), yp.get(), atol.get()}) detail::use_eigen_vector_ops(v);
  Eigen::Map<Eigen::VectorXd> ym(N_VGetArrayPointer(y.get()), 2 * n);
  Eigen::Map<Eigen::VectorXd> ypm(N_VGetArrayPointer(yp.get()), 2 * n);
  Eigen::Map<Eigen::VectorXd> atolm(N_VGetArrayPointer(atol.get()), 2 * n);
  ym << q0, v0;
  ypm << v0, a0;
  atolm.head(n).setConstant(options.displacement_tolerance_m);
  atolm.tail(n).setConstant(options.velocity_tolerance_m_per_s);

  std::unique_ptr<void, IdaDeleter> ida(IDACreate(ctx));
  if (!ida) throw NumericalError("IDACreate failed");
  void* mem = ida.get();
  check(IDAInit(mem, residual_callback, 0.0, y.get(), yp.get()), "IDAInit");
  check(IDASVtolerances(mem, options.relative_tolerance, atol.get()), "IDASVtolerances");
  check(IDASetUserData(mem, &problem), "IDASetUserData");
  const auto nnz = static_cast<sunindextype>(problem.jacobian.a.nonZeros());
  std::unique_ptr<_generic_SUNMatrix, MatrixDeleter> jac(SUNSparseMatrix(2 * n, 2 * n, nnz, CSC_MAT, ctx));
  std::unique_ptr<_generic_SUNLinearSolver, SolverDeleter> klu(SUNLinSol_KLU(y.get(), jac.get(), ctx));
  if (!jac || !klu) throw NumericalError("creating the KLU sparse solver failed");
  check(IDASetLinearSolver(mem, klu.get(), jac.get()), "IDASetLinearSolver");
  check(IDASetJacFn(mem, jacobian_callback), "IDASetJacFn");
  double max_step_s = limits.limit_s(0.0, options.output_step_s + limits.default_s);
  check(IDASetMaxStep(mem, max_step_s), "IDASetMaxStep");
  check(IDASetMaxOrd(mem, options.max_order), "IDASetMaxOrd");
  check(IDASetStopTime(mem, options.duration_s), "IDASetStopTime");
  check(IDASetMaxNumSteps(mem, options.max_steps), "IDASetMaxNumSteps");

  IntegrationSummary summary;
  summary.max_step_s = limits.default_s;
  summary.defect_max_step_s = limits.defect_s;
  observer(0.0, q0, v0, a0);
  const auto output_count = static_cast<long>(std::floor(options.duration_s / options.output_step_s + 1e-9));
  Eigen::VectorXd q(n), v(n), a(n);
  for (long k = 1; k <= output_count; ++k) {
    const double tout = std::min(static_cast<double>(k) * options.output_step_s, options.duration_s);
    // IDA may already stand up to one step past the last output: look one default step ahead
    // so that the small defect step is in force before a wheel reaches the defect.
    const double limit = limits.limit_s(tout - options.output_step_s, tout + limits.default_s);
    if (limit != max_step_s) {
      max_step_s = limit;
      check(IDASetMaxStep(mem, max_step_s), "IDASetMaxStep");
    }
    sunrealtype t_reached = 0.0;
    const int flag = IDASolve(mem, tout, &t_reached, y.get(), yp.get(), IDA_NORMAL);
    if (flag < 0) {
      long steps = 0;
      IDAGetNumSteps(mem, &steps);
      throw NumericalError(
          fmt::format("the time integration failed at t = {:.6g} s after {} steps: {} ({}); "
                      "try a smaller simulation.max_step_s, a looser simulation.relative_tolerance, "
                      "or a larger simulation.max_steps",
                      t_reached, steps, flag_name(flag), flag));
    }
    long steps_so_far = 0;
    IDAGetNumSteps(mem, &steps_so_far);
    if (steps_so_far > options.max_steps) {
      throw NumericalError(fmt::format(
          "the time integration needed more than simulation.max_steps = {} steps (reached t = {:.6g} s "
          "of {:.6g} s); raise simulation.max_steps or loosen simulation.relative_tolerance",
          options.max_steps, t_reached, options.duration_s));
    }
    q = ym.head(n);
    v = ym.tail(n);
    a = ypm.tail(n);
    observer(t_reached, q, v, a);
  }
  IDAGetNumSteps(mem, &summary.steps);
  IDAGetNumResEvals(mem, &summary.residual_evaluations);
  IDAGetNumJacEvals(mem, &summary.jacobian_evaluations);
  IDAGetNumNonlinSolvIters(mem, &summary.nonlinear_iterations);
  IDAGetNumErrTestFails(mem, &summary.error_test_failures);
  IDAGetNumNonlinSolvConvFails(mem, &summary.convergence_failures);
  IDAGetLastStep(mem, &summary.last_step_s);
  summary.wall_time_s = seconds_since(wall_start);
  return summary;
}

}  // namespace railvib::vehicle_track
