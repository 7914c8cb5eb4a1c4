// A serial arm as a model file states it: DH rows, joint types, inertial data, gravity.
//
// A Model is validated once by load_model and never changes afterwards (docs/design.md). Its
// values are expressions (numbers, named parameters, `pi/2`, ...): the generator keeps them
// exact, the numeric backends evaluate them with `evaluate_model`.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "expr.hpp"

namespace dhgen {

/// The most DH rows a model file holds (load_model refuses more), and so the most joints,
/// a row being possibly fixed: the one joint cap. Kernels are made for no more joints
/// (require_joint_count, runtime/kernels.hpp) and every analysis's fixed-size work buffers are
/// sized by it. docs/benchmarks.md (Scaling) measures the generator up to it.
constexpr int max_joints = 24;

enum class Convention { standard, modified };
enum class JointType { revolute, prismatic, fixed };

const char* to_string(Convention c);
const char* to_string(JointType j);

/// One DH row and the rigid body that ends in its frame.
/// Standard DH (docs/methods.md §1): T = Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha).
/// Modified DH (Craig): row i holds (a_{i-1}, alpha_{i-1}, d_i, theta_i) and
/// T = Rot_x(alpha) Trans_x(a) Rot_z(theta) Trans_z(d).
/// Revolute: theta = q + theta; prismatic: d = q + d; fixed: no joint variable.
struct Link {
  std::string name;  // identifier; "link<i>" (1-based) when the file gives none
  JointType joint = JointType::revolute;
  Expr a, alpha, d, theta;      // m, rad, m, rad
  Expr mass;                    // kg
  std::array<Expr, 3> com;      // centre of mass in this link's own frame, m
  std::array<Expr, 6> inertia;  // about the COM in link axes: Ixx Iyy Izz Ixy Iyz Ixz, kg m^2
  std::optional<double> q_min, q_max;  // joint limits (rad or m), when the file gives them
  // Actuation, Corke's Link properties referred to the motor (docs/methods.md §4, Actuation
  // and friction): motor inertia Jm (kg m^2), gear ratio G (motor/joint velocity, non-zero),
  // viscous friction B (N m s/rad) and Coulomb friction Tc (N m) for positive and negative
  // joint velocity. The defaults (0, 1, 0, [0, 0]) are a rigid joint without friction.
  Expr Jm, G = Expr::number("1"), B;
  std::array<Expr, 2> Tc;
  int line = 0;  // line of the row in the model file (1-based)
};

/// How the Coulomb term's sign is taken (docs/methods.md §4): sign(qd), discontinuous at rest as
/// in Corke's toolbox, or tanh(qd / v), smooth, for a velocity scale v > 0.
enum class Coulomb { sign, tanh };
const char* to_string(Coulomb c);

/// "x", "y", "z", "wx", "wy" or "wz" for a task axis 0 to 5 (Model::task).
inline const char* axis_name(int axis) {
  static const char* const names[] = {"x", "y", "z", "wx", "wy", "wz"};
  return names[axis];
}

/// True for a task row of the angular velocity (wx, wy, wz).
inline bool is_angular_row(int row) { return row >= 3; }

/// The largest magnitude of a constant the generator folds (generator/chain.cpp) and of a
/// parameter value set by with_parameters: products of a few of them (m c^2 g, ...) then stay
/// far from a double's overflow at 1.8e308.
constexpr double kMaxConstant = 1e15;

struct Parameter {
  std::string name;   // identifier; becomes a field of the generated Params struct
  double value;       // the value in use: the file's, unless with_parameters changed it
  double file_value;  // the file's value: the generated Params default
};

struct Model {
  std::string name;  // identifier: namespace and file names of the generated kernels
  std::string description;
  std::string source;  // path the model was read from ("<text>" for in-memory input)
  std::string sha256;  // of the file's bytes, hex
  Convention convention = Convention::standard;
  std::array<Expr, 3> gravity;  // gravitational acceleration in the base frame, m/s^2
  std::vector<int> task;        // task rows of the geometric Jacobian: 0-2 = x, y, z (position),
                                // 3-5 = wx, wy, wz (angular velocity); ascending
  std::vector<Parameter> parameters;
  std::vector<Link> links;
  std::map<std::string, int> lines;        // line of every expression field, by path ("links[2].a")
  bool allow_nonphysical_inertia = false;  // the file accepts inertias that break I1 + I2 >= I3
  Coulomb coulomb = Coulomb::sign;         // `coulomb: sign | tanh`
  double coulomb_velocity = 0;             // v of tanh(qd / v) (rad/s or m/s); 0 with sign

  /// Number of joint variables (revolute and prismatic rows).
  int dof() const;
  /// Parameter values in declaration order (Parameter::value).
  std::vector<double> default_parameters() const;
};

/// One thing wrong with a model file: its line (1-based; 0 for the file as a whole), the field
/// path ("links[2].a", empty for the file as a whole) and what is wrong.
struct ModelProblem {
  int line;
  std::string field;
  std::string message;
};

/// Thrown for any invalid model file, with every problem the loader found in it (file order).
/// what() has a line "FILE:LINE: field 'F': message" per problem, with "(lists count from 1)"
/// after a field path with an index (links[2].a is the second row), and without the field
/// part for errors of the file as a whole. file, line, field and message are the first
/// problem's.
class ModelError : public std::runtime_error {
 public:
  ModelError(const std::string& file, int line, const std::string& field,
             const std::string& message);
  /// `problems` must not be empty.
  ModelError(const std::string& file, const std::vector<ModelProblem>& problems);
  std::string file;
  int line;
  std::string field;
  std::string message;
  std::vector<ModelProblem> problems;  // all of them, the first one included
};

/// Calls `f(path, e)` for every expression of `model` with its field path as messages name it
/// ("gravity[1]", "links[2].a", "links[2].inertia[4]"); Model::lines holds the lines of those
/// the file gives.
void for_each_value(const Model& model,
                    const std::function<void(const std::string&, const Expr&)>& f);

/// Reads and validates a model file. Throws ModelError; nothing is half-loaded.
/// Warnings (such as unused parameters) are appended to `warnings` when it is given.
Model load_model(const std::string& path, std::vector<std::string>* warnings = nullptr);

/// `text` quoted for a message that reaches a terminal: control characters escaped (\xNN) and
/// anything past 60 characters cut to "...".
std::string quote_for_message(const std::string& text);
/// The same from text in memory; `source` names it in messages.
Model load_model_text(const std::string& text, const std::string& source,
                      std::vector<std::string>* warnings = nullptr);
/// The same from data that is no file (Arm.from_dict's JSON text, python/arm_data.cpp): the
/// same checks, every problem and warning located by field path alone (links[3].name), the
/// Model without lines (Model::lines empty, Link::line 0).
Model load_model_data(const std::string& text, const std::string& source,
                      std::vector<std::string>* warnings = nullptr);
/// " (line N)" for a message that names a field of a model, or nothing where there is no line
/// (0: a model from data).
std::string line_note(int line);

/// `model` as model-file text that load_model_text reads back into the same rows, bodies,
/// actuation, gravity and task (model_writer.cpp): every value as its expression's text, in m
/// and rad, the parameters at their values in use (Parameter::value), no comments.
std::string model_yaml(const Model& model);

/// `model` with the named parameters set to new values (e.g. from `--param m_load=2`), checked
/// as the loader checks the file's values: every value finite, masses >= 0, inertias those of
/// a rigid body. The analyses and backends then use these values (they are the new defaults).
/// An unknown name, or a value that is not finite, is subnormal or exceeds kMaxConstant in
/// magnitude, throws std::invalid_argument (the first listing the model's parameters); a
/// value the model's checks refuse throws ModelError naming the field and the changed
/// parameters.
Model with_parameters(Model model, const std::vector<std::pair<std::string, double>>& values);

/// A link with every value evaluated.
struct NumericLink {
  JointType joint;
  double a, alpha, d, theta;
  double mass;
  Eigen::Vector3d com;
  Eigen::Matrix3d inertia;      // symmetric, about the COM, link axes
  double Jm = 0, G = 1, B = 0;  // motor inertia, gear ratio, viscous friction (motor side)
  Eigen::Vector2d Tc = {0, 0};  // Coulomb friction for qd > 0 and qd < 0 (motor side)
};

/// A Model evaluated at one set of parameter values, for the numeric backends.
struct NumericModel {
  std::string name;
  Convention convention;
  Eigen::Vector3d gravity;
  std::vector<int> task;
  std::vector<NumericLink> links;
  int dof;
  Coulomb coulomb = Coulomb::sign;
  double coulomb_velocity = 0;
};

/// Evaluates every expression of `model` with `parameters` (in Model::parameters order;
/// empty means Parameter::value, the file's unless with_parameters changed them). Throws
/// std::invalid_argument on a size mismatch.
NumericModel evaluate_model(const Model& model, const std::vector<double>& parameters = {});

}  // namespace dhgen
