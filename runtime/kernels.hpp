// The kernel interface: the spine of dhgen (docs/design.md, Data flow).
//
// Three implementations hold the same quantities: the generated kernels (closed forms emitted
// by the generator), the numeric reference model (computed directly from the DH rows) and
// Orocos KDL. Every analysis runs on any of them, and `dhgen compare` holds them against each
// other.
//
// Conventions for every kernel:
//  - n = dof() joint variables, m = task_rows() task rows, L = frame_count() DH rows.
//  - Inputs first (q, qd, qdd: n each, rad or m, and their rates), then one output pointer
//    to caller-owned storage of the documented size. Kernels never allocate.
//  - Matrices are stored column-major (Eigen's default), vectors as plain arrays.
//  - Everything is expressed in the base frame unless a comment says otherwise.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <initializer_list>
#include <string>
#include <vector>

#include "kernel_abi.h"
#include "model.hpp"

namespace dhgen {

/// One row of the kernel table (kernel_abi.h, DHGEN_KERNELS): what every list of kernels
/// is made from.
struct KernelInfo {
  const char* name;     // as in the emitted C++ and in `dhgen generate --json`
  int inputs;           // 1: q; 2: q, qd; 3: q, qd, qdd
  int rows, cols;       // the output's shape; dof, task_rows, frame_count, ... as kernel_dim
  const char* symbol;   // in comments and wrappers (M)
  const char* tex;      // in LaTeX
  const char* summary;  // one line
  /// The output's number of entries for an arm of n joints, m task rows, L DH rows and b base
  /// parameters (b < 0: not given; a kernel that needs it throws std::logic_error).
  int size(int n, int m, int L, int b = -1) const;
};
/// Codes of KernelInfo::rows and cols that stand for the arm's sizes: STANDARD is 10 n (the
/// standard inertial parameters), BASE the number of base parameters (docs/methods.md §8).
namespace kernel_dim {
// DOF2: 2 dof; DOFSQ: dof^2
constexpr int DOF = -1, TASK = -2, FRAMES = -3, DOF2 = -4, STANDARD = -5, BASE = -6, DOFSQ = -7;
}

/// Every kernel, in table order.
const std::vector<KernelInfo>& kernel_table();

/// Names of the kernels, in table order.
const std::vector<std::string>& kernel_names();

/// The index in kernel_table() of the kernel named `name` (for Kernels::call_batch); throws
/// std::out_of_range "no kernel 'name'" for a name the table does not hold.
std::size_t kernel_index(const std::string& name);

// The arguments of each kind of kernel (KernelInfo::inputs).
#define DHGEN_ARGS_Q const double *q, double *out
#define DHGEN_ARGS_QD const double *q, const double *qd, double *out
#define DHGEN_ARGS_QDD const double *q, const double *qd, const double *qdd, double *out
// The same with the sines and cosines of the joint angles after q (the `_sincos` kernels).
#define DHGEN_SINCOS_ARGS_Q const double *q, const double *sin_q, const double *cos_q, double *out
#define DHGEN_SINCOS_ARGS_QD \
  const double *q, const double *sin_q, const double *cos_q, const double *qd, double *out
#define DHGEN_SINCOS_ARGS_QDD                                                             \
  const double *q, const double *sin_q, const double *cos_q, const double *qd, const double *qdd, \
      double *out

class Kernels {
 public:
  virtual ~Kernels() = default;

  virtual std::string backend() const = 0;  // "generated", "numeric", "kdl"
  /// Whether several threads may call this object's kernels at once, as the analyses' parallel
  /// loops do (maps, trajectory sweeps, placements); false runs them on one thread.
  virtual bool thread_safe() const { return true; }
  virtual int dof() const = 0;
  virtual int task_rows() const = 0;
  virtual int frame_count() const = 0;
  /// The standard parameters (base_parameters.hpp) whose regressor columns regressor_base
  /// holds, ascending: one per base parameter (docs/methods.md §8).
  virtual const std::vector<int>& base_columns() const = 0;

  // The kernels of the table (kernel_abi.h), each `void name(inputs..., double* out) const`:
  //  fk(q, out)                  end point (origin of the last DH frame): out[0..2] position
  //                              (m), out[3..11] orientation P_n, 3x3 column-major
  //  frames(q, out)              every DH frame after row i (i = 1..L): out[12 (i-1) ...] =
  //                              position (3) then rotation (9, column-major); 12 L
  //  jacobian(q, out)            task-row Jacobian, m x n: du/dq for x, y, z, the geometric
  //                              Jacobian's angular row for wx, wy, wz
  //  jacobian_geometric(q, out)  6 x n: rows 0..2 linear velocity, 3..5 angular
  //  jacobian_dot(q, qd, out)    sum_j dJ/dq_j qd_j, m x n
  //  mass_matrix(q, out)         M(q), n x n (kg m^2, kg m, kg)
  //  coriolis(q, qd, out)        C(q, qd) in Christoffel form (docs/methods.md §4), n x n
  //  gravity(q, out)             g(q) = dV/dq, n (N m or N)
  //  inverse_dynamics(q, qd, qdd, out)  tau = M qdd + C qd + g + tau_f, n
  //  kinetic_energy(q, qd, out)  T (J), 1, the rotors' 1/2 G^2 Jm qd^2 included
  //  potential_energy(q, out)    V = -sum m_i g^T r_i (J), 1
  //  friction(q, qd, out)        joint friction tau_f(qd) of the motors and gears, n (N m or N);
  //                              M holds their rotor inertias G^2 Jm (docs/methods.md §4)
  //  forward_dynamics(q, qd, tau, out)  qdd = M^-1 (tau - C qd - g - tau_f), n; tau (N m or N) comes
  //                              in the third (qdd) argument. Where M(q) is singular (a chain
  //                              without mass) every entry it leaves undetermined is NaN: the
  //                              one case a kernel writes NaN; `acceleration` turns it into an
  //                              error (docs/methods.md §4)
  //  mass_matrix_inverse(q, out) M(q)^-1, n x n; NaN where M(q) is singular, as above
  //  inverse_dynamics_derivatives(q, qd, qdd, out)  n x 2n: columns 0..n-1 dtau/dq (entry
  //                              (i, j) = dtau_i/dq_j), columns n..2n-1 dtau/dqd; dtau/dqdd = M
  //  regressor(q, qd, qdd, out)  Y, n x 10 n: tau = Y pi, pi the standard inertial parameters
  //                              of base_parameters.hpp (docs/methods.md §8)
  //  regressor_base(q, qd, qdd, out)  the columns base_columns() of Y, n x b
  //  jacobian_hessian(q, out)    m x n^2: columns k n .. k n + n - 1 hold dJ/dq_k (entry
  //                              (i, k n + j) = d J_ij / dq_k, out[(k n + j) m + i])
  //  manipulability_gradient(q, out)  dw/dq, n, of w = sqrt(det(J J^T)) (|det J| for a
  //                              square J; docs/methods.md §3); NaN where J J^T is singular
  //                              (w = 0 is a kink of w, where it has no gradient)
#define DHGEN_PURE_KERNEL(name, inputs, ...) virtual void name(DHGEN_ARGS_##inputs) const = 0;
  DHGEN_KERNELS(DHGEN_PURE_KERNEL)
#undef DHGEN_PURE_KERNEL

  // Every kernel again from the sines and cosines of the joint angles as well,
  // `name_sincos(q, sin_q, cos_q, inputs..., out)` (sin_q[i] = sin q[i], cos_q[i] = cos q[i];
  // n each, the entries of prismatic joints unread), as a controller or an analysis that has
  // them calls it: the generated kernels then evaluate no sine or cosine (angle sums by the
  // sum identities, so results differ from the plain kernel's by rounding only, a few 1e-16
  // relative to the entries' scale); the numeric and KDL backends compute from q as their
  // plain kernels do.
#define DHGEN_SINCOS_KERNEL(name, inputs, ...) \
  virtual void name##_sincos(DHGEN_SINCOS_ARGS_##inputs) const;
  DHGEN_KERNELS(DHGEN_SINCOS_KERNEL)
#undef DHGEN_SINCOS_KERNEL

  /// Closed-form inverse kinematics beside the table (kernel_abi.h, dhgen_ik_fn): every solution
  /// of the end frame's pose (R row-major, then p), at most DHGEN_IK_MAX_SOLUTIONS of dof()
  /// values, with their flags (DHGEN_IK_*). Only where has_inverse_kinematics(); otherwise it
  /// throws std::logic_error, and ik_structure() says why (analysis/ik_all.hpp then runs the
  /// numeric solver).
  virtual bool has_inverse_kinematics() const { return false; }
  virtual std::string ik_structure() const;
  virtual void inverse_kinematics(const double* pose, const double* free_joints, double* solutions,
                                  int* out_count, int* flags) const;

  /// Kernel `index` of kernel_table() with its inputs (those it does not take may be null).
  void call(std::size_t index, const double* q, const double* qd, const double* qdd,
            double* out) const;
  /// The same through its `_sincos` entry point.
  void call_sincos(std::size_t index, const double* q, const double* sin_q, const double* cos_q,
                   const double* qd, const double* qdd, double* out) const;
  /// Kernel `index` at `count` states at once (docs/design.md, Batches): q, qd, qdd row-major,
  /// count x n (state i's at q + n i; those the kernel does not take may be null), out count x
  /// output_size(index) (state i's at out + output_size(index) i). Every output is the one
  /// `call` gives at that state, bit for bit: the generated backend evaluates W states at a time
  /// in the lanes of SSE2, AVX2 or AVX-512 (kernel_abi.h, name_batch), the others one state after
  /// another. Above batch_split states the batch is split over `threads` threads (0:
  /// batch_threads(); 1 on a backend that is not thread_safe()); the result does not depend on
  /// their number.
  void call_batch(std::size_t index, std::ptrdiff_t count, const double* q, const double* qd,
                  const double* qdd, double* out, int threads = 0) const;
  static constexpr std::ptrdiff_t batch_split = 4096;
  /// The number of values kernel `index` writes for one state of this arm.
  int output_size(std::size_t index) const;
  /// Whether this backend computes kernel `index` (KDL has no derivatives of the dynamics);
  /// one it does not throws std::logic_error when called.
  virtual bool provides(std::size_t /*index*/) const { return true; }

  // Convenience wrappers for analyses (these allocate their results; the kernels do not).
  // Each checks the sizes of its arguments: std::invalid_argument "M: q has 5 entries,
  // expected 6".
  Eigen::VectorXd position(const Eigen::VectorXd& q) const;
  Eigen::Matrix3d orientation(const Eigen::VectorXd& q) const;
  Eigen::MatrixXd J(const Eigen::VectorXd& q) const;
  Eigen::MatrixXd Jgeo(const Eigen::VectorXd& q) const;
  Eigen::MatrixXd Jdot(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  /// jacobian_hessian: m x n^2, block k (columns k n .. k n + n - 1) dJ/dq_k.
  Eigen::MatrixXd dJ(const Eigen::VectorXd& q) const;
  /// manipulability_gradient: dw/dq, n.
  Eigen::VectorXd dw(const Eigen::VectorXd& q) const;
  Eigen::MatrixXd M(const Eigen::VectorXd& q) const;
  Eigen::MatrixXd C(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  Eigen::VectorXd g(const Eigen::VectorXd& q) const;
  Eigen::VectorXd tau(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                      const Eigen::VectorXd& qdd) const;
  double T(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  double V(const Eigen::VectorXd& q) const;
  Eigen::VectorXd tau_f(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  /// Forward dynamics qdd(q, qd, tau); std::domain_error when M(q) is singular.
  Eigen::VectorXd acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                               const Eigen::VectorXd& torque) const;
  /// M(q)^-1; std::domain_error when M(q) is singular.
  Eigen::MatrixXd M_inverse(const Eigen::VectorXd& q) const;
  /// [dtau/dq, dtau/dqd], n x 2n.
  Eigen::MatrixXd tau_derivatives(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                  const Eigen::VectorXd& qdd) const;
  Eigen::MatrixXd Y(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                    const Eigen::VectorXd& qdd) const;
  Eigen::MatrixXd Yb(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                     const Eigen::VectorXd& qdd) const;

 protected:
  /// One thread's share of call_batch (the same arguments): by default `call` state by state.
  virtual void batch(std::size_t index, std::ptrdiff_t count, const double* q, const double* qd,
                     const double* qdd, double* out) const;
};

/// The threads a batch is split over: DHGEN_THREADS when set (a whole number from 1 to 1024:
/// std::invalid_argument otherwise), else OpenMP's (OMP_NUM_THREADS, or every core); 1 in a
/// build without OpenMP.
int batch_threads();

/// Kernels are made for at most max_joints joints (model.hpp), the capacity of every
/// analysis's work buffers: throws std::invalid_argument "model 'robot': N joints, expected at
/// most 24" above it. Every backend's constructor and make_kernels call it.
void require_joint_count(const std::string& robot, int dof);

/// An input of a kernel, named for messages: `size` doubles at `data`.
struct NamedInput {
  const char* name;
  const double* data;
  std::ptrdiff_t size;
};

/// The singular-M flag of forward_dynamics and mass_matrix_inverse (NaN entries among
/// `out[0..size)`) as std::domain_error: "<what>: q[2] is not finite (nan)" when one of
/// `inputs` is not finite (the kernels propagate it), else "<what>: the mass matrix M(q) is
/// singular at this q ...".
void require_regular(const char* what, const double* out, std::ptrdiff_t size,
                     std::initializer_list<NamedInput> inputs);

}  // namespace dhgen
