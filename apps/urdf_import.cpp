// dhgen import: a URDF's serial chain to a model file (urdf_import.hpp).
//
// The chain is read at q = 0 in the URDF root frame: each movable joint is a line (a point and
// the axis's direction) and the bodies between movable joints are rigid groups of links. The DH
// frames follow from the lines ℓ_0 = z of the root frame, ℓ_1..ℓ_n = the joint axes and
// ℓ_n+1 = z of the last link's frame: frame k (k = 1..n+1) has its x along the common normal of
// ℓ_k-1 and ℓ_k, its origin and z on ℓ_k (standard DH) or on ℓ_k-1 (modified DH). Row 0 (fixed)
// goes from the root frame to frame 1, row k (joint k) from frame k to k+1, and row n+1 (fixed)
// from frame n+1 to the last link's frame; a fixed row that is the identity is left out.
#include "urdf_import.hpp"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>

namespace dhgen::cli {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double tiny = 1e-12;  // below it a length (m), a sine or a distance is zero

struct Line {
  Vector3d p, u;  // a point and the unit direction
};
struct Frame {
  Vector3d o, x, z;
};

/// A rigid group of URDF links at q = 0: mass, COM and inertia about the COM, in root axes.
struct Body {
  double mass = 0;
  Vector3d com = Vector3d::Zero();
  Matrix3d inertia = Matrix3d::Zero();
  std::vector<std::string> links;

  void add(double m, const Vector3d& c, const Matrix3d& I) {
    if (m <= 0 && I.isZero()) return;
    const double total = mass + m;
    const Vector3d merged = total > 0 ? ((mass * com + m * c) / total).eval() : com;
    const auto shift = [](double mass_, const Vector3d& r) {  // parallel axes
      return (mass_ * (r.squaredNorm() * Matrix3d::Identity() - r * r.transpose())).eval();
    };
    inertia = inertia + shift(mass, com - merged) + I + shift(m, c - merged);
    mass = total;
    com = merged;
  }
};

struct Joint {
  std::string name, parent, child;
  JointType type;
  Line axis;
  std::optional<std::pair<double, double>> limits;
  Body body;  // the links it moves up to the next movable joint
};

struct Chain {
  std::string name, root, end_link;
  std::vector<Joint> joints;
  Isometry3d end = Isometry3d::Identity();
  std::vector<std::string> base_links;  // links before the first movable joint
};

/// The line of `<TAG ... name="NAME"` in `text` (1-based), or 1 when it cannot be found.
int line_of_element(const std::string& text, const std::string& tag, const std::string& name) {
  for (std::size_t at = text.find("<" + tag); at != std::string::npos;
       at = text.find("<" + tag, at + 1)) {
    const std::size_t end = text.find('>', at);
    const std::string element = text.substr(at, end == std::string::npos ? end : end - at);
    if (element.find("name=\"" + name + "\"") != std::string::npos ||
        element.find("name='" + name + "'") != std::string::npos)
      return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  }
  return 1;
}

Isometry3d to_isometry(const urdf::Pose& pose) {
  Isometry3d T = Isometry3d::Identity();
  T.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  T.translation() = Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

class ChainReader {
 public:
  ChainReader(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  Chain read(const urdf::ModelInterface& model) {
    Chain chain;
    chain.name = model.getName();
    urdf::LinkConstSharedPtr link = model.getRoot();
    chain.root = link->name;
    Isometry3d T = Isometry3d::Identity();
    add_link(*link, T, chain);
    while (!link->child_joints.empty()) {
      if (link->child_joints.size() > 1)
        fail("link", link->name,
             "link '" + link->name + "' has " + std::to_string(link->child_joints.size()) +
                 " child joints (a branch); a DH table is one serial chain");
      const urdf::Joint& joint = *link->child_joints.front();
      T = T * to_isometry(joint.parent_to_joint_origin_transform);
      if (joint.type != urdf::Joint::FIXED) chain.joints.push_back(movable(joint, T));
      link = model.getLink(joint.child_link_name);
      add_link(*link, T, chain);
    }
    if (chain.joints.empty()) fail("robot", chain.name, "the URDF has no movable joint");
    chain.end = T;
    chain.end_link = link->name;
    return chain;
  }

 private:
  [[noreturn]] void fail(const std::string& tag, const std::string& name,
                         const std::string& message) const {
    throw ModelError(source_, line_of_element(text_, tag, name), "", message);
  }

  Joint movable(const urdf::Joint& joint, const Isometry3d& T) const {
    const auto refuse = [&](const std::string& why) {
      fail("joint", joint.name, "joint '" + joint.name + "' " + why);
    };
    if (joint.mimic)
      refuse("mimics joint '" + joint.mimic->joint_name +
             "'; a DH row's joint variable is its own (write the mimicking joint as fixed, or "
             "leave it out)");
    if (joint.type == urdf::Joint::FLOATING || joint.type == urdf::Joint::PLANAR)
      refuse(std::string("is ") + (joint.type == urdf::Joint::FLOATING ? "floating" : "planar") +
             ": a DH row has one revolute or prismatic joint variable");
    if (joint.type == urdf::Joint::UNKNOWN) refuse("has an unknown type");
    const Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (axis.norm() < tiny) refuse("has a zero axis");
    Joint out;
    out.name = joint.name;
    out.parent = joint.parent_link_name;
    out.child = joint.child_link_name;
    out.type = joint.type == urdf::Joint::PRISMATIC ? JointType::prismatic : JointType::revolute;
    out.axis = {T.translation(), T.linear() * axis.normalized()};
    if (joint.type != urdf::Joint::CONTINUOUS && joint.limits &&
        joint.limits->lower < joint.limits->upper)
      out.limits = std::pair{joint.limits->lower, joint.limits->upper};
    return out;
  }

  /// The link's inertial, in root axes, into the body of the last movable joint.
  static void add_link(const urdf::Link& link, const Isometry3d& T, Chain& chain) {
    Body* body = chain.joints.empty() ? nullptr : &chain.joints.back().body;
    if (!body) chain.base_links.push_back(link.name);
    if (!body || !link.inertial) {
      if (body) body->links.push_back(link.name);
      return;
    }
    const urdf::Inertial& in = *link.inertial;
    const Isometry3d F = T * to_isometry(in.origin);
    Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    body->add(in.mass, F.translation(), F.linear() * I * F.linear().transpose());
    body->links.push_back(link.name);
  }

  const std::string& text_;
  const std::string& source_;
};

/// The frame on line `A` (at_first) or `C` whose x is the common normal of A and C. Where the
/// normal is not unique (parallel lines) it is the one through `preferred`'s origin, and where
/// it has no direction (intersecting or collinear lines) its sign or direction follows
/// `preferred`'s x.
Frame normal_frame(const Line& A, const Line& C, bool at_first, const Frame& preferred) {
  const Vector3d w = A.u.cross(C.u);
  Vector3d pa, pc;
  if (w.norm() > tiny) {
    const Vector3d d0 = C.p - A.p;
    pa = A.p + d0.cross(C.u).dot(w) / w.squaredNorm() * A.u;
    pc = C.p + d0.cross(A.u).dot(w) / w.squaredNorm() * C.u;
  } else {
    pa = A.p + (preferred.o - A.p).dot(A.u) * A.u;
    pc = C.p + (pa - C.p).dot(C.u) * C.u;
  }
  Vector3d x = pc - pa;
  if (x.norm() > tiny) {
    x.normalize();
  } else if (w.norm() > tiny) {
    x = w.normalized();
    if (x.dot(preferred.x) < 0) x = -x;
  } else {
    x = preferred.x - preferred.x.dot(A.u) * A.u;
    if (x.norm() < tiny) x = A.u.unitOrthogonal();
    x.normalize();
  }
  return at_first ? Frame{pa, x, A.u} : Frame{pc, x, C.u};
}

struct Row {
  double a, alpha, d, theta;
};

double signed_angle(const Vector3d& from, const Vector3d& to, const Vector3d& about) {
  return std::atan2(from.cross(to).dot(about), from.dot(to));
}

/// The DH row from frame P to frame C (docs/methods.md §1).
Row dh_row(const Frame& P, const Frame& C, Convention convention) {
  const Vector3d step = C.o - P.o;
  if (convention == Convention::standard)
    return {step.dot(C.x), signed_angle(P.z, C.z, C.x), step.dot(P.z), signed_angle(P.x, C.x, P.z)};
  return {step.dot(P.x), signed_angle(P.z, C.z, P.x), step.dot(C.z), signed_angle(P.x, C.x, C.z)};
}

Frame frame_of(const Isometry3d& T) {
  return {T.translation(), T.linear().col(0), T.linear().col(2)};
}

/// The DH frames 0..n+2 of the chain (see the top of this file).
std::vector<Frame> dh_frames(const Chain& chain, Convention convention) {
  const Frame base = frame_of(Isometry3d::Identity()), end = frame_of(chain.end);
  std::vector<Line> lines = {{base.o, base.z}};
  for (const Joint& j : chain.joints) lines.push_back(j.axis);
  lines.push_back({end.o, end.z});
  std::vector<Frame> frames = {base};
  const bool at_first = convention == Convention::modified;
  for (std::size_t k = 1; k < lines.size(); ++k)
    frames.push_back(normal_frame(lines[k - 1], lines[k], at_first,
                                  k + 1 == lines.size() ? end : frames.back()));
  frames.push_back(end);
  return frames;
}

/// Shortest text that reads back to `value` exactly, or from 12 digits on within 1e-15 of
/// max(|value|, 1) (a difference's rounding noise: -0.0203, not -0.02030000000000004), and exact
/// zeros for |value| < tiny.
std::string number(double value) {
  if (std::abs(value) < tiny) return "0";
  char text[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    const double back = std::strtod(text, nullptr);
    if (back == value ||
        (digits >= 12 && std::abs(back - value) <= 1e-15 * std::max(std::abs(value), 1.0)))
      break;
  }
  return text;
}

/// An angle as a multiple of pi/2 where it is one within `tiny`, else as a number.
std::string angle(double value) {
  const double quarters = std::round(value / (M_PI / 2));
  if (std::abs(value - quarters * M_PI / 2) > tiny) return number(value);
  static const char* const names[] = {"-pi", "-pi/2", "0", "pi/2", "pi"};
  return quarters >= -2 && quarters <= 2 ? names[static_cast<int>(quarters) + 2]
                                         : number(quarters) + "*pi/2";
}

/// `text` as a model-file name: invalid characters become '_', and a name the loader would
/// still refuse becomes `fallback`.
std::string identifier(const std::string& text, const std::string& fallback) {
  std::string out;
  for (char c : text) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    if (!ok) c = '_';
    if (c == '_' && !out.empty() && out.back() == '_') continue;
    out += c;
  }
  if (!out.empty() && std::isdigit(static_cast<unsigned char>(out[0]))) out = "j" + out;
  const bool reserved =
      out.size() > 1 && out[0] == '_' && std::isupper(static_cast<unsigned char>(out[1]));
  return is_identifier(out) && !reserved ? out : fallback;
}

/// One row of the model file, with its comment.
void write_row(std::string& out, const std::string& name, JointType type, const Row& row,
               std::string comment) {
  for (char& c : comment)  // URDF names may hold anything: the comment stays one line
    if (std::iscntrl(static_cast<unsigned char>(c))) c = '?';
  out += "  - name: " + name + "    # " + comment + "\n";
  out += std::string("    joint: ") + to_string(type) + "\n";
  out += "    a: " + number(row.a) + "\n    alpha: " + angle(row.alpha) + "\n";
  out += "    d: " + number(row.d) + "\n    theta: " + angle(row.theta) + "\n";
}

/// Mass, COM and inertia of `body` in frame F (a massless body writes nothing).
void write_body(std::string& out, const Body& body, const Frame& F) {
  if (body.mass <= 0 && body.inertia.isZero()) return;
  Matrix3d R;
  R.col(0) = F.x;
  R.col(2) = F.z;
  R.col(1) = F.z.cross(F.x);
  const Vector3d c = R.transpose() * (body.com - F.o);
  const Matrix3d I = R.transpose() * body.inertia * R;
  out += "    mass: " + number(body.mass) + "\n";
  out += "    com: [" + number(c.x()) + ", " + number(c.y()) + ", " + number(c.z()) + "]\n";
  out += "    inertia: {xx: " + number(I(0, 0)) + ", yy: " + number(I(1, 1)) +
         ", zz: " + number(I(2, 2)) + ", xy: " + number(I(0, 1)) + ", xz: " + number(I(0, 2)) +
         ", yz: " + number(I(1, 2)) + "}\n";
}

/// False for an inertia whose principal moments break I1 + I2 >= I3 (as the loader checks it).
bool is_physical(const Body& body) {
  const Vector3d m =
      Eigen::SelfAdjointEigenSolver<Matrix3d>(body.inertia, Eigen::EigenvaluesOnly).eigenvalues();
  return m[0] + m[1] >= m[2] - 1e-9 * m.cwiseAbs().maxCoeff();
}

bool is_identity(const Row& r) {
  return std::abs(r.a) < tiny && std::abs(r.d) < tiny && std::abs(r.alpha) < tiny &&
         std::abs(r.theta) < tiny;
}

std::string header(const Chain& chain, const std::string& source, const ImportOptions& o) {
  std::string out = "# Imported by dhgen import from " + source + " (URDF robot '" + chain.name +
                    "'): DH rows from the joint axes at q = 0; q is the URDF's joint values.\n";
  out += "name: " + identifier(chain.name, "imported") + "\n";
  out += std::string("convention: ") + to_string(o.convention) + "\n";
  out += "gravity: [" + number(o.gravity.x()) + ", " + number(o.gravity.y()) + ", " +
         number(o.gravity.z()) + "]    # URDF states none: dhgen import --gravity\n";
  for (const Joint& j : chain.joints)
    if (!is_physical(j.body)) {
      out += "allow_nonphysical_inertia: true    # the URDF's inertia of '" + j.child +
             "' breaks I1 + I2 >= I3\n";
      break;
    }
  if (!chain.base_links.empty())
    out += "# Fixed to the base, not modelled: " + chain.base_links.front() +
           (chain.base_links.size() > 1
                ? " and " + std::to_string(chain.base_links.size() - 1) + " more"
                : std::string()) +
           "\n";
  return out + "links:\n";
}

}  // namespace

std::string import_urdf(const std::string& text, const std::string& source,
                        const ImportOptions& options) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model)
    throw ModelError(source, 1, "", "urdfdom cannot read the file as URDF (its message is above)");
  const Chain chain = ChainReader(text, source).read(*model);
  if (chain.joints.size() + 2 > static_cast<std::size_t>(max_joints))
    throw ModelError(source, line_of_element(text, "robot", chain.name), "",
                     std::to_string(chain.joints.size()) + " movable joints; dhgen takes at most " +
                         std::to_string(max_joints) + " DH rows");
  const std::vector<Frame> frames = dh_frames(chain, options.convention);
  std::string out = header(chain, source, options);
  std::set<std::string> names;
  const auto unique = [&](const std::string& wanted, const std::string& fallback) {
    std::string name = identifier(wanted, fallback);
    if (!names.insert(name).second) names.insert(name = fallback);
    return name;
  };
  const Row base = dh_row(frames[0], frames[1], options.convention);
  if (!is_identity(base))
    write_row(out, unique("base", "base_row"), JointType::fixed, base,
              "fixed: the URDF root frame '" + chain.root + "' to the first DH frame");
  for (std::size_t k = 0; k < chain.joints.size(); ++k) {
    const Joint& j = chain.joints[k];
    std::string comment = "URDF joint '" + j.name + "': '" + j.parent + "' -> '" + j.child + "'";
    if (j.body.links.size() > 1)
      comment += " (with " + std::to_string(j.body.links.size() - 1) + " link(s) fixed to it)";
    write_row(out, unique(j.name, "joint" + std::to_string(k + 1)), j.type,
              dh_row(frames[k + 1], frames[k + 2], options.convention), comment);
    write_body(out, j.body, frames[k + 2]);
    if (j.limits)
      out += "    limits: [" + number(j.limits->first) + ", " + number(j.limits->second) + "]\n";
  }
  const Row tool = dh_row(frames[frames.size() - 2], frames.back(), options.convention);
  if (!is_identity(tool))
    write_row(out, unique("tool", "tool_row"), JointType::fixed, tool,
              "fixed: to the frame of the last URDF link '" + chain.end_link + "'");
  return out;
}

}  // namespace dhgen::cli
