// Model files: the bundled robots load with the values their sources give, every kind of
// bad input is rejected with a message naming file, line and field, the expression
// language stays closed, and SHA-256 matches the FIPS 180-4 test vectors.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>

#include "model.hpp"
#include "sha256.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

using test::bundled_model_names;
using test::robot_path;

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

/// End point of the last row's frame at joint values q (docs/methods.md §1; Craig's form for the
/// modified convention). An independent few-line product, to check the DH tables.
Eigen::Vector3d end_point(const NumericModel& m, const Eigen::VectorXd& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  int j = 0;
  for (const NumericLink& l : m.links) {
    double theta = l.theta, d = l.d;
    if (l.joint == JointType::revolute) theta += q[j++];
    if (l.joint == JointType::prismatic) d += q[j++];
    const Eigen::AngleAxisd rz(theta, Eigen::Vector3d::UnitZ()),
        rx(l.alpha, Eigen::Vector3d::UnitX());
    const Eigen::Translation3d tz(0, 0, d), tx(l.a, 0, 0);
    T = m.convention == Convention::standard ? T * rz * tz * tx * rx : T * rx * tx * rz * tz;
  }
  return T.translation();
}

// ---------------------------------------------------------------- bundled models

struct Expected {
  const char* name;
  int dof;
  std::size_t links;
  std::vector<std::string> nonphysical;  // links whose published inertia needs the opt-out
};
const Expected bundled[] = {{"planar2r", 2, 2, {}},
                            {"puma3", 3, 4, {"links[1].inertia"}},
                            {"puma560", 6, 6, {"links[1].inertia", "links[3].inertia"}},
                            {"stanford", 6, 6, {"links[5].inertia"}},
                            {"panda", 7, 8, {}}};

TEST(BundledModels, EveryFileLoadsWithoutUnexpectedWarnings) {
  const std::vector<std::string> names = bundled_model_names();
  ASSERT_FALSE(names.empty());
  for (const std::string& name : names) {
    std::vector<std::string> warnings;
    const Model m = load_model(robot_path(name), &warnings);
    EXPECT_EQ(m.name, name);
    EXPECT_EQ(m.source, robot_path(name));
    EXPECT_EQ(m.sha256, sha256_hex(read_bytes(robot_path(name))));
    for (const std::string& w : warnings)
      EXPECT_NE(w.find("allow_nonphysical_inertia is set"), std::string::npos) << name << ": " << w;
  }
}

TEST(BundledModels, SizesAndNonphysicalInertiaWarnings) {
  for (const Expected& e : bundled) {
    SCOPED_TRACE(e.name);
    std::vector<std::string> warnings;
    const Model m = load_model(robot_path(e.name), &warnings);
    EXPECT_EQ(m.dof(), e.dof);
    EXPECT_EQ(m.links.size(), e.links);
    ASSERT_EQ(warnings.size(), e.nonphysical.size());
    for (std::size_t i = 0; i < warnings.size(); ++i) {
      EXPECT_NE(warnings[i].find(e.nonphysical[i]), std::string::npos) << warnings[i];
      EXPECT_NE(warnings[i].find("triangle inequality"), std::string::npos) << warnings[i];
    }
  }
}

TEST(BundledModels, Puma3MatchesMethodsSection2) {
  const Model model = load_model(robot_path("puma3"));
  const NumericModel m = evaluate_model(model);
  ASSERT_EQ(m.links.size(), 4u);
  EXPECT_EQ(m.convention, Convention::standard);
  EXPECT_EQ(m.task, (std::vector<int>{0, 1, 2}));
  EXPECT_MATRIX_NEAR(m.gravity, Eigen::Vector3d(0, 0, -9.81), 1e-15);
  // Rows (a, alpha, d, theta offset), docs/methods.md §2 / thesis table 2.3.
  const double rows[4][4] = {{0, M_PI / 2, 0.6604, M_PI},
                             {0.432, 0, 0.14909, M_PI},
                             {0.02032, -M_PI / 2, 0, -M_PI / 2},
                             {0, M_PI / 2, 0.432, 0}};
  const double masses[3] = {2.27, 15.91, 11.36};
  const double moments[3][3] = {
      {0.00376, 0.0169, 0.00376}, {0.1237, 0.9897, 0.9897}, {0.7067, 0.7067, 0.0074}};
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(i + 1);
    const NumericLink& l = m.links[i];
    EXPECT_DOUBLE_EQ(l.a, rows[i][0]);
    EXPECT_DOUBLE_EQ(l.alpha, rows[i][1]);
    EXPECT_DOUBLE_EQ(l.d, rows[i][2]);
    EXPECT_DOUBLE_EQ(l.theta, rows[i][3]);
    EXPECT_EQ(l.joint, i < 3 ? JointType::revolute : JointType::fixed);
    EXPECT_DOUBLE_EQ(l.mass, i < 3 ? masses[i] : 0.0);
    if (i < 3)
      EXPECT_MATRIX_NEAR(
          l.inertia,
          Eigen::Vector3d(moments[i][0], moments[i][1], moments[i][2]).asDiagonal().toDenseMatrix(),
          1e-15);
  }
  EXPECT_MATRIX_NEAR(end_point(m, Eigen::Vector3d::Zero()),
                     Eigen::Vector3d(0.864, 0.14909, 0.68072), 1e-12);
  // The twists stay exact expressions, not rounded numbers (docs/methods.md §1).
  EXPECT_EQ(model.links[0].alpha.str(), "(pi / 2)");
}

TEST(BundledModels, ZeroPoseEndPoints) {
  const NumericModel puma = evaluate_model(load_model(robot_path("puma560")));
  EXPECT_MATRIX_NEAR(end_point(puma, Eigen::VectorXd::Zero(6)),
                     Eigen::Vector3d(0.4521, -0.15005, 0.4318), 1e-12);
  const NumericModel panda = evaluate_model(load_model(robot_path("panda")));
  EXPECT_EQ(panda.convention, Convention::modified);
  EXPECT_MATRIX_NEAR(end_point(panda, Eigen::VectorXd::Zero(7)), Eigen::Vector3d(0.088, 0, 0.926),
                     1e-12);
  const NumericModel stanford = evaluate_model(load_model(robot_path("stanford")));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q[2] = 0.5;  // prismatic joint 3, m
  EXPECT_MATRIX_NEAR(end_point(stanford, q), Eigen::Vector3d(0, 0.154, 0.412 + 0.5 + 0.263), 1e-12);
  EXPECT_EQ(stanford.links[2].joint, JointType::prismatic);
}

TEST(BundledModels, Planar2rIsParameterised) {
  const Model model = load_model(robot_path("planar2r"));
  ASSERT_EQ(model.parameters.size(), 4u);
  EXPECT_EQ(model.task, (std::vector<int>{0, 1}));
  const NumericModel m = evaluate_model(model);
  EXPECT_DOUBLE_EQ(m.links[1].a, 0.25);
  EXPECT_DOUBLE_EQ(m.links[1].com.x(), -0.125);
  EXPECT_DOUBLE_EQ(m.links[1].inertia(2, 2), 1.0 * 0.25 * 0.25 / 12);
  EXPECT_DOUBLE_EQ(m.links[1].inertia(0, 0), 0.0);
  // Parameters in declaration order: l1, l2, m1, m2.
  const NumericModel longer = evaluate_model(model, {0.5, 0.25, 2.0, 1.0});
  EXPECT_DOUBLE_EQ(longer.links[0].com.x(), -0.25);
  EXPECT_DOUBLE_EQ(longer.links[0].inertia(1, 1), 2.0 * 0.5 * 0.5 / 12);
}

TEST(BundledModels, PandaFullInertiaOrder) {
  // Gaz et al. link 1: Ixy = -1.39e-4, Ixz = 6.772e-3, Iyz = 1.9169e-2.
  const NumericModel m = evaluate_model(load_model(robot_path("panda")));
  const Eigen::Matrix3d& I = m.links[0].inertia;
  EXPECT_DOUBLE_EQ(I(0, 1), -1.39e-4);
  EXPECT_DOUBLE_EQ(I(0, 2), 6.772e-3);
  EXPECT_DOUBLE_EQ(I(1, 2), 1.9169e-2);
  EXPECT_DOUBLE_EQ(I(2, 1), 1.9169e-2);
  EXPECT_DOUBLE_EQ(m.links[6].mass, 0.735522);
}

TEST(BundledModels, JointLimits) {
  const Model m = load_model(robot_path("puma560"));
  ASSERT_TRUE(m.links[1].q_min && m.links[1].q_max);
  EXPECT_DOUBLE_EQ(*m.links[1].q_min, -45 * M_PI / 180);
  EXPECT_DOUBLE_EQ(*m.links[1].q_max, 225 * M_PI / 180);
  EXPECT_FALSE(load_model(robot_path("planar2r")).links[0].q_min);
}

// ---------------------------------------------------------------- rejected input

// A valid one-link model. Lines: 1 name, 2 gravity, 3 links, 4 mass, 5 com, 6 inertia,
// 7 joint, 8 a, 9 alpha, 10 d, 11 theta; text appended by the cases starts on line 12.
const std::string base =
    "name: arm\n"
    "gravity: [0, 0, -9.81]\n"
    "links:\n"
    "  - mass: 1\n"
    "    com: [0, 0, 0]\n"
    "    inertia: [0, 0, 0]\n"
    "    joint: revolute\n"
    "    a: 0.5\n"
    "    alpha: 0\n"
    "    d: 0\n"
    "    theta: 0\n";

/// `base` with the link's line `key: value` replaced, or removed when `value` is empty
/// (not for `mass`, the key that opens the list item).
std::string with_link_value(const std::string& key, const std::string& value) {
  std::string text = base;
  for (const std::string indent : {"    ", "  - "}) {
    const std::size_t at = text.find("\n" + indent + key + ":");
    if (at == std::string::npos) continue;
    const std::size_t end = text.find('\n', at + 1);
    return text.replace(at + 1, end - at, value.empty() ? "" : indent + key + ": " + value + "\n");
  }
  ADD_FAILURE() << "no key " << key << " in the base model";
  return text;
}

/// Asserts that `text` is rejected with a message naming bad.yaml, `line`, `field` and
/// containing `message`.
void expect_rejected(const std::string& text, int line, const std::string& field,
                     const std::string& message) {
  try {
    load_model_text(text, "bad.yaml");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const ModelError& e) {
    const std::string what = e.what();
    const std::string where = line > 0 ? "bad.yaml:" + std::to_string(line) + ":" : "bad.yaml:";
    EXPECT_EQ(what.rfind(where, 0), 0u) << what;
    if (field.empty())  // an error of the file as a whole names no field
      EXPECT_EQ(what.find("field '"), std::string::npos) << what;
    else
      EXPECT_NE(what.find("field '" + field + "'"), std::string::npos) << what;
    EXPECT_NE(what.find(message), std::string::npos) << what;
    EXPECT_EQ(e.line, line) << what;
  }
}

TEST(RejectedInput, TheBaseModelIsValid) {
  std::vector<std::string> warnings;
  const Model m = load_model_text(base, "bad.yaml", &warnings);
  EXPECT_EQ(m.dof(), 1);
  EXPECT_EQ(m.links[0].name, "link1");
  EXPECT_EQ(m.links[0].line, 4);
  EXPECT_EQ(m.source, "bad.yaml");
  EXPECT_EQ(m.sha256, sha256_hex(base));
  EXPECT_TRUE(warnings.empty());
}

TEST(RejectedInput, UnknownKeys) {
  expect_rejected(base + "colour: red\n", 12, "colour",
                  "unknown key 'colour'; expected one of name, description, convention");
  expect_rejected(base + "    mas: 1\n", 12, "links[1].mas",
                  "unknown key 'mas'; expected one of name, joint, a, alpha");
  expect_rejected(base + "    a: 2\n", 12, "links[1].a",
                  "duplicate key 'a' (first given on line 8)");
  expect_rejected(base + "<<: {x: 1}\n", 12, "<<", "unknown key '<<'");
}

TEST(RejectedInput, MissingFields) {
  expect_rejected(base.substr(base.find('\n') + 1), 1, "name", "missing required key 'name'");
  expect_rejected("name: arm\ngravity: [0, 0, -9.81]\n", 1, "links",
                  "missing required key 'links'");
  expect_rejected(with_link_value("joint", ""), 4, "links[1].joint", "missing required key 'joint'");
  // a, alpha, d and theta default to 0, a row without mass is massless (test_model_format.cpp);
  // a row with a mass needs its centre of mass and inertia.
  for (const char* key : {"com", "inertia"})
    expect_rejected(with_link_value(key, ""), 4, std::string("links[1].") + key,
                    std::string("missing required key '") + key + "'");
  // A forgotten mass line must not load as a massless link.
  const std::string no_mass =
      "name: arm\ngravity: [0, 0, -9.81]\nlinks:\n  - joint: revolute\n"
      "    a: 0.5\n    alpha: 0\n    d: 0\n    theta: 0\n"
      "    com: [0, 0, 0]\n    inertia: [0, 0, 0]\n";
  expect_rejected(no_mass, 9, "links[1].com", "a row with a centre of mass or an inertia needs its mass");
}

TEST(RejectedInput, MistypedFields) {
  expect_rejected(with_link_value("a", "[1, 2]"), 8, "links[1].a",
                  "expected a number or an expression such as pi/2 or l1/2, got a list");
  expect_rejected(with_link_value("alpha", "{x: 1}"), 9, "links[1].alpha", "got a mapping");
  expect_rejected(with_link_value("mass", "~"), 4, "links[1].mass", "got nothing");
  expect_rejected("name: arm\ngravity: 9.81\nlinks: []\n", 2, "gravity",
                  "expected a list of 3 values [x, y, z], got the scalar '9.81'");
  expect_rejected("name: arm\ngravity: [0, -9.81]\nlinks: []\n", 2, "gravity",
                  "got a list of 2 item(s)");
  expect_rejected(with_link_value("com", "[0, 0]"), 5, "links[1].com",
                  "expected a list of 3 values");
  expect_rejected(
      with_link_value("inertia", "[1, 1, 1, 0]"), 6, "links[1].inertia",
      "expected [Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or {xx: , yy: , zz: , xy: , xz: , "
      "yz: }, got a list of 4 items");
  expect_rejected("- 1\n- 2\n", 1, "", "expected a mapping of model keys");
  expect_rejected("", 1, "", "got nothing");
  expect_rejected("name: [arm]\n", 1, "name", "expected a name, got a list");
  expect_rejected("name: arm\ngravity: [0, 0, 0]\nlinks: {joint: revolute}\n", 3, "links",
                  "expected a list of 1 to 24 DH rows, got a mapping");
  expect_rejected("name: arm\ngravity: [0, 0, 0]\nlinks:\n  - 5\n", 4, "links[1]",
                  "expected a mapping (joint, a, alpha, d, theta, ...)");
  expect_rejected(base + "allow_nonphysical_inertia: yes\n", 12, "allow_nonphysical_inertia",
                  "expected true or false, got 'yes'");
}

TEST(RejectedInput, UnknownJointTypeAndConvention) {
  expect_rejected(with_link_value("joint", "spherical"), 7, "links[1].joint",
                  "unknown joint type 'spherical'; expected one of revolute, prismatic, fixed");
  expect_rejected(base + "convention: craig\n", 12, "convention",
                  "unknown convention 'craig'; expected standard or modified");
}

TEST(RejectedInput, NegativeMass) {
  expect_rejected(with_link_value("mass", "-1"), 4, "links[1].mass", "negative mass -1 kg");
  expect_rejected(with_link_value("mass", "m") + "parameters: {m: -2}\n", 4, "links[1].mass",
                  "negative mass -2 kg");
  EXPECT_NO_THROW(load_model_text(with_link_value("mass", "0"), "bad.yaml"));
}

TEST(RejectedInput, NonphysicalInertia) {
  expect_rejected(with_link_value("inertia", "[1, 1, 1, 2, 0, 0]"), 6, "links[1].inertia",
                  "inertia is not positive semidefinite");
  expect_rejected(with_link_value("inertia", "[-1, 1, 1]"), 6, "links[1].inertia",
                  "not positive semidefinite");
  expect_rejected(with_link_value("inertia", "[1, 1, 3]"), 6, "links[1].inertia",
                  "principal moments (1, 1, 3) break the triangle inequality I1 + I2 >= I3");
  // Off-diagonal terms count: the diagonal (1, 2, 2) is fine, the principal moments
  // (1, 1, 3) are not.
  expect_rejected(with_link_value("inertia", "[1, 2, 2, 0, 1, 0]"), 6, "links[1].inertia",
                  "principal moments (1, 1, 3) break the triangle inequality");
  // A thin rod sits on the boundary, up to rounding of the published digits.
  EXPECT_NO_THROW(
      load_model_text(with_link_value("inertia", "[0, 0.0052083333, 0.0052083333]"), "bad.yaml"));
  EXPECT_NO_THROW(load_model_text(with_link_value("inertia", "[0.002, 0.001, 0.001]"), "bad.yaml"));
}

TEST(RejectedInput, NonphysicalInertiaOptOut) {
  const std::string rod = with_link_value("inertia", "[0, 0.35, 0]");
  expect_rejected(rod, 6, "links[1].inertia", "set allow_nonphysical_inertia: true");
  std::vector<std::string> warnings;
  EXPECT_NO_THROW(
      load_model_text(rod + "allow_nonphysical_inertia: true\n", "bad.yaml", &warnings));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].rfind("bad.yaml: links[1].inertia: principal moments (0, 0, 0.35)", 0), 0u)
      << warnings[0];
  // The opt-out covers the triangle inequality only, never an indefinite inertia.
  expect_rejected(with_link_value("inertia", "[-1, 1, 1]") + "allow_nonphysical_inertia: true\n", 6,
                  "links[1].inertia", "not positive semidefinite");
  warnings.clear();
  load_model_text(base + "allow_nonphysical_inertia: true\n", "bad.yaml", &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  // Located by the key's line: appended text starts on line 12.
  EXPECT_EQ(warnings[0],
            "bad.yaml: allow_nonphysical_inertia is set (line 12) but every inertia is physical");
}

TEST(RejectedInput, NonFiniteNumbers) {
  for (const char* text : {".inf", "-.inf", "+.Inf", ".nan", ".NaN"})
    expect_rejected(with_link_value("a", text), 8, "links[1].a",
                    std::string("non-finite number '") + text + "'");
  expect_rejected(with_link_value("a", "1/0"), 8, "links[1].a",
                  "'1/0' evaluates to inf with the parameters' default values");
  expect_rejected(with_link_value("a", "sqrt(-1)"), 8, "links[1].a", "evaluates to");
  expect_rejected(with_link_value("a", "1e400"), 8, "links[1].a", "evaluates to inf");
  expect_rejected(with_link_value("a", "1/(l-1)") + "parameters: {l: 1}\n", 8, "links[1].a",
                  "evaluates to inf");
  expect_rejected(base + "parameters: {l: .inf}\n", 12, "parameters.l", "non-finite number");
  expect_rejected("name: arm\ngravity: [0, 0, .nan]\nlinks: []\n", 2, "gravity[3]", "non-finite");
}

TEST(RejectedInput, UnknownParameters) {
  expect_rejected(with_link_value("a", "l9"), 8, "links[1].a",
                  "unknown parameter 'l9' in 'l9'; the file declares no parameters");
  expect_rejected(with_link_value("a", "2*l9") + "parameters: {l1: 1, l2: 2}\n", 8, "links[1].a",
                  "unknown parameter 'l9' in '2*l9'; declared parameters: l1, l2");
  // A Python-style injection is just an unknown name, then a syntax error.
  expect_rejected(with_link_value("a", "__import__"), 8, "links[1].a",
                  "unknown parameter '__import__'");
  expect_rejected(with_link_value("a", "__import__('os')"), 8, "links[1].a",
                  "malformed expression");
}

TEST(RejectedInput, MalformedExpressions) {
  expect_rejected(with_link_value("a", "1+"), 8, "links[1].a",
                  "malformed expression '1+': expected a number, a name or '(' at column 3");
  expect_rejected(with_link_value("a", "pi//2"), 8, "links[1].a", "unexpected '/' at column 4");
  expect_rejected(with_link_value("a", "'system(\"x\")'"), 8, "links[1].a", "malformed expression");
  expect_rejected(with_link_value("a", "a;b"), 8, "links[1].a", "unexpected ';'");
  expect_rejected(with_link_value("a", "exp(1)"), 8, "links[1].a", "malformed expression 'exp(1)'");
  expect_rejected(with_link_value("a", "true"), 8, "links[1].a", "reserved word");
  expect_rejected(with_link_value("a", "0x10"), 8, "links[1].a", "malformed expression");
  expect_rejected(with_link_value("a", "''"), 8, "links[1].a", "malformed expression ''");
}

TEST(RejectedInput, ActuationBounds) {
  // Motors and gears (docs/methods.md §4): G != 0, Jm >= 0, B >= 0, Tc+ >= 0 >= Tc-.
  const Model m = load_model_text(base + "    Jm: 2e-4\n    G: -62.6\n    B: 1e-3\n    Tc: [0.4, -0.4]\n",
                                  "bad.yaml");
  EXPECT_DOUBLE_EQ(evaluate_model(m).links[0].G, -62.6);
  expect_rejected(base + "    G: 0\n", 12, "links[1].G", "gear ratio 0");
  expect_rejected(base + "    G: g\nparameters: {g: 0}\n", 12, "links[1].G", "gear ratio 0");
  expect_rejected(base + "    Jm: -1e-4\n", 12, "links[1].Jm", "negative motor inertia");
  expect_rejected(base + "    B: -1e-3\n", 12, "links[1].B", "negative viscous friction");
  expect_rejected(base + "    Tc: [-0.2, 0.1]\n", 12, "links[1].Tc", "would drive the joint");
  expect_rejected(base + "    Tc: [0.2, 0.1]\n", 12, "links[1].Tc", "would drive the joint");
  expect_rejected(base + "    Tc: [0.2]\n", 12, "links[1].Tc", "expected [Tc+, Tc-]");
  expect_rejected(base + "    Tc: [0.2, x]\n", 12, "links[1].Tc[2]", "unknown parameter 'x'");
  expect_rejected(with_link_value("joint", "fixed") + "    Jm: 1e-4\n", 12, "links[1].Jm",
                  "a fixed row has no joint to actuate");
  expect_rejected(base + "coulomb: tanh\n", 12, "coulomb", "needs coulomb_velocity");
  expect_rejected(base + "coulomb: tanh\ncoulomb_velocity: 0\n", 13, "coulomb_velocity",
                  "expected a velocity scale > 0");
  expect_rejected(base + "coulomb: tanh\ncoulomb_velocity: v\nparameters: {v: 1}\n", 13,
                  "coulomb_velocity", "parameters cannot be used here");
  expect_rejected(base + "coulomb: smooth\n", 12, "coulomb", "expected sign or tanh");
  expect_rejected(base + "coulomb_velocity: 0.1\n", 12, "coulomb_velocity", "coulomb: tanh only");
  // --param values are checked as the file's are.
  const Model p = load_model_text(base + "    G: g\nparameters: {g: -10}\n", "p.yaml");
  EXPECT_THROW(with_parameters(p, {{"g", 0.0}}), ModelError);
  EXPECT_DOUBLE_EQ(evaluate_model(with_parameters(p, {{"g", 20.0}})).links[0].G, 20);
}

TEST(RejectedInput, ParametersAndLimitsAreConstants) {
  expect_rejected(base + "parameters: {l1: [1]}\n", 12, "parameters.l1", "expected a number");
  expect_rejected(base + "parameters: {l1: 1, l2: l1}\n", 12, "parameters.l2",
                  "expected a constant, found the name 'l1'");
  expect_rejected(base + "parameters: [l1]\n", 12, "parameters",
                  "expected a mapping of parameter names");
  expect_rejected(base + "parameters: {l1: 1, l1: 2}\n", 12, "parameters.l1",
                  "duplicate parameter 'l1'");
  expect_rejected(base + "    limits: [1, 0]\n", 12, "links[1].limits",
                  "expected min < max, got [1, 0]");
  expect_rejected(base + "    limits: [-1]\n", 12, "links[1].limits", "expected [min, max]");
  expect_rejected(base + "    limits: [-lim, 1]\nparameters: {lim: 1}\n", 12, "links[1].limits[1]",
                  "parameters cannot be used here");
  expect_rejected(with_link_value("joint", "fixed") + "    limits: [-1, 1]\n", 12,
                  "links[1].limits", "a fixed row has no joint variable to limit");
  const Model m = load_model_text(base + "    limits: [-pi/2, pi/2]\n", "bad.yaml");
  EXPECT_DOUBLE_EQ(*m.links[0].q_max, M_PI / 2);
}

TEST(RejectedInput, Names) {
  for (const char* name : {"9lives", "int", "pi", "a-b", "__x", "_Arm", "'arm; rm -rf /'"})
    expect_rejected(std::string("name: ") + name + base.substr(base.find('\n')), 1, "name",
                    "is not a valid name");
  expect_rejected(base + "    name: a.b\n", 12, "links[1].name", "'a.b' is not a valid name");
  expect_rejected(base + "parameters: {__import__: 1}\n", 12, "parameters.__import__",
                  "not a valid name");
  expect_rejected(base + "parameters: {two words: 1}\n", 12, "parameters.two words",
                  "not a valid name");
  const std::string two =
      base + "    name: arm1\n" + base.substr(base.find("  - mass")) + "    name: arm1\n";
  expect_rejected(two, 13, "links[2]", "duplicate link name 'arm1' (also links[1], line 4)");
}

TEST(RejectedInput, NoJoint) {
  expect_rejected(with_link_value("joint", "fixed"), 3, "links",
                  "the model has no joint: every row is fixed");
  expect_rejected("name: arm\ngravity: [0, 0, 0]\nlinks: []\n", 3, "links",
                  "expected a list of 1 to 24 DH rows, got a list of 0 item(s)");
}

TEST(RejectedInput, Task) {
  expect_rejected(base + "task: [y, x]\n", 12, "task",
                  "expected a non-empty subset of [x, y, z, wx, wy, wz] in that order");
  expect_rejected(base + "task: [x, wz, wy]\n", 12, "task", "in that order, without repeats");
  expect_rejected(base + "task: [x, y, z, wx, wy, wz, x]\n", 12, "task", "got a list of 7");
  expect_rejected(base + "task: [x, x]\n", 12, "task", "without repeats");
  expect_rejected(base + "task: [x, w]\n", 12, "task[2]", "unknown task coordinate 'w'");
  expect_rejected(base + "task: []\n", 12, "task", "got a list of 0 item(s)");
  EXPECT_EQ(load_model_text(base + "task: [x, z]\n", "bad.yaml").task, (std::vector<int>{0, 2}));
  EXPECT_EQ(load_model_text(base + "task: [x, y, z, wz]\n", "bad.yaml").task,
            (std::vector<int>{0, 1, 2, 5}));
  EXPECT_EQ(load_model_text(base + "task: [x, y, z, wx, wy, wz]\n", "bad.yaml").task,
            (std::vector<int>{0, 1, 2, 3, 4, 5}));
}

TEST(RejectedInput, Description) {
  const Model m = load_model_text(base + "description: >\n  two\n  lines\n", "bad.yaml");
  EXPECT_EQ(m.description, "two lines");
  expect_rejected(base + "description: ends */ a comment\n", 12, "description",
                  "must not contain '*/'");
  expect_rejected(base + "description: \"a\\\\b\"\n", 12, "description",
                  "control characters or '\\'");
  expect_rejected(base + "description: \"bell \\a\"\n", 12, "description", "control characters");
}

TEST(RejectedInput, YamlSyntaxError) {
  try {
    load_model_text("name: arm\ngravity: [0, 0, -9.81\nlinks: []\n", "bad.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const ModelError& e) {
    EXPECT_GT(e.line, 0);
    EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
  }
}

TEST(RejectedInput, Sizes) {
  expect_rejected(base + "# " + std::string(1 << 20, 'x') + "\n", 0, "", "larger than 1 MiB");
  std::string many = base;
  for (int i = 0; i < 24; ++i) many += base.substr(base.find("  - mass"));
  expect_rejected(many, 3, "links",
                  "a list of 25 DH rows; dhgen takes at most 24, because the size of its "
                  "kernels, and the time to generate and compile them, grow as the square of "
                  "the number of joints");
  // 24 rows are accepted.
  EXPECT_NO_THROW(load_model_text(many.substr(0, many.rfind("  - mass")), "bad.yaml"));
}

TEST(RejectedInput, UnreadableFile) {
  const std::string path = "/nonexistent/dir/robot.yaml";
  try {
    load_model(path);
    ADD_FAILURE() << "accepted";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.file, path);
    EXPECT_EQ(e.line, 0);
    EXPECT_NE(std::string(e.what()).find("cannot read file"), std::string::npos) << e.what();
  }
}

TEST(Warnings, UnusedParameters) {
  std::vector<std::string> warnings;
  const Model m = load_model_text(with_link_value("a", "l1") + "parameters: {l1: 0.5, spare: 3}\n",
                                  "bad.yaml", &warnings);
  EXPECT_EQ(m.parameters.size(), 2u);
  EXPECT_EQ(warnings, (std::vector<std::string>{"bad.yaml: parameter 'spare' is never used"}));
  // Without a warnings vector the model still loads.
  EXPECT_NO_THROW(load_model_text(base + "parameters: {spare: 3}\n", "bad.yaml"));
}

// ---------------------------------------------------------------- hostile input

TEST(HostileInput, NumbersHaveBoundedExponentsAndDigits) {
  for (const char* text : {"1e-9999999", "1e-99999999999999999999", "1e999", "2.5E+401"})
    expect_rejected(with_link_value("a", text), 8, "links[1].a",
                    "the decimal exponent of a number must lie within +-400");
  expect_rejected(with_link_value("a", "0.12345678901234567890123456789012345678901"), 8,
                  "links[1].a", "a number has at most 40 significant digits");
  // Leading zeros are not significant; the bounds themselves are accepted.
  EXPECT_NO_THROW(load_model_text(
      with_link_value("a", "0.000000000000000000000000000000000000000005"), "bad.yaml"));
  EXPECT_NO_THROW(load_model_text(with_link_value("a", "1e-400"), "bad.yaml"));
  EXPECT_NO_THROW(load_model_text(with_link_value("a", "5e-0000000000000000001"), "bad.yaml"));
}

TEST(HostileInput, PowersAndExpansionsAreBounded) {
  expect_rejected(with_link_value("a", "(1+1e-9)^1000000000"), 8, "links[1].a",
                  "the exponent of '^' is 1e+09; expected a value within +-64 at column 9");
  const std::string l1 = "parameters: {l1: 0.5, l2: 0.2, l3: 0.1}\n";
  expect_rejected(with_link_value("a", "(l1/2+0.5)^2000") + l1, 8, "links[1].a",
                  "the exponent of '^' is 2000");
  expect_rejected(with_link_value("a", "l1^-65") + l1, 8, "links[1].a",
                  "the exponent of '^' is -65");
  expect_rejected(with_link_value("a", "((l1+1)^32)^4") + l1, 8, "links[1].a",
                  "expanding this exactly gives a polynomial of degree above 64");
  expect_rejected(with_link_value("a", "(l1+l2+l3+1)^40") + l1, 8, "links[1].a",
                  "is too large: expanding this exactly gives up to 12341 terms, more than the "
                  "64 a model value may have");
  expect_rejected(with_link_value("a", "(l1+l2+l3+1)^6") + l1, 8, "links[1].a",
                  "expanding this exactly gives up to 84 terms");
  expect_rejected(with_link_value("a", "(1.2345678901234567890123456789e-300)^64"), 8, "links[1].a",
                  "expanding this exactly gives numbers of more than 65536 bits");
  // Up to the bounds: degree 64, and 64 terms (4 x 4 x 4 before like terms combine).
  EXPECT_NO_THROW(
      load_model_text(with_link_value("a", "(l1+l2+l3+1)^2*l1^61/(1+l2)") + l1, "bad.yaml"));
  EXPECT_NO_THROW(load_model_text(with_link_value("a", "(l1+l2+l3+1)^4") + l1, "bad.yaml"));
  EXPECT_NO_THROW(load_model_text(
      with_link_value("a", "(l1+l2+l3+1)*(l1+l2+l3+1)*(l1+l2+l3+1)") + l1, "bad.yaml"));
}

TEST(HostileInput, AValueThatWouldExpandPastItsBoundFailsAtLoadTime) {
  // Issue 24: 8008 terms once expanded, which the derivation multiplies further (generate ran
  // out of memory after minutes). The loader refuses it before any derivation, at its field.
  const std::string params =
      "parameters: {l1: 0.25, l2: 0.25, l3: 0.1, l4: 0.1, l5: 0.1, l6: 0.1}\n";
  expect_rejected(with_link_value("a", "\"(l1+l2+l3+l4+l5+l6+1)^10\"") + params, 8, "links[1].a",
                  "expression '(l1+l2+l3+l4+l5+l6+1)^10' is too large: expanding this exactly "
                  "gives up to 8008 terms, more than the 64 a model value may have at column 22");
  // Every field, and inside functions too.
  expect_rejected(with_link_value("mass", "(l1+l2+l3+l4+l5+l6+1)^3") + params, 4, "links[1].mass",
                  "up to 84 terms");
  expect_rejected(with_link_value("alpha", "sin((l1+l2+l3+l4+l5+l6+1)^3)") + params, 9,
                  "links[1].alpha", "up to 84 terms");
}

TEST(HostileInput, NamesThatAreMacrosOrUsedByTheGeneratedCode) {
  // Macros of the headers generated kernels include, C++ keywords, reserved identifiers and
  // the generated code's own names: each would break or change the emitted code.
  for (const char* name : {"errno",
                           "EOF",
                           "M_PI",
                           "INFINITY",
                           "NAN",
                           "HUGE_VAL",
                           "assert",
                           "stdin",
                           "EIGEN_DEVICE_FUNC",
                           "DHGEN_KERNEL_ABI_VERSION",
                           "Eigen",
                           "std",
                           "dhgen",
                           "char16_t",
                           "co_await",
                           "linux",
                           "q",
                           "qd",
                           "qdd",
                           "p",
                           "out",
                           "params",
                           "Params",
                           "t0",
                           "t12",
                           "s1",
                           "c12",
                           "s1_2_10",
                           "sn0",
                           "cn3",
                           "x__y",
                           "_Q"}) {
    SCOPED_TRACE(name);
    expect_rejected(std::string("name: ") + name + base.substr(base.find('\n')), 1, "name",
                    "is not a valid name");
    expect_rejected(base + "parameters: {" + name + ": 1}\n", 12, std::string("parameters.") + name,
                    "not a valid name");
  }
  // Names near those stay valid.
  for (const char* name :
       {"l1", "errno_", "m_pi", "t", "s", "c", "t_1", "cost", "s1x", "Params2", "qq"})
    EXPECT_NO_THROW(
        load_model_text(base + "parameters: {" + std::string(name) + ": 1}\n", "bad.yaml"))
        << name;
}

TEST(HostileInput, OneDocumentWithoutTags) {
  expect_rejected(base + "---\nname: other\n", 12, "",
                  "a second YAML document; a model file holds exactly one");
  for (const char* tagged : {"!!python/object/apply:os.system ['ls']", "!!str 0.5", "!x 0.5",
                             "!<tag:yaml.org,2002:float> 0.5"})
    expect_rejected(with_link_value("a", tagged), 8, "links[1].a", "unsupported YAML tag");
  expect_rejected(base + "!!python/object:x colour: red\n", 12, "", "unsupported YAML tag");
  // Nested aliases are followed within a budget, not expanded exponentially.
  std::string laughs = base + "description: &a [x, x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'j'; ++c) {
    laughs += std::string("x") + c + ": &" + c + " [";
    for (int i = 0; i < 10; ++i) laughs += std::string(i ? ", *" : "*") + static_cast<char>(c - 1);
    laughs += "]\n";
  }
  try {
    load_model_text(laughs, "bad.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.message, "the document's aliases expand to more than 100000 nodes");
    EXPECT_GE(e.line, 12);
  }
  // A quoted scalar (YAML's "!" tag) and an explicit document start are plain YAML.
  EXPECT_NO_THROW(load_model_text("---\n" + with_link_value("a", "'0.5'"), "bad.yaml"));
}

// ---------------------------------------------------------------- expression language

TEST(Expressions, AcceptsTheModelFileLanguage) {
  const std::map<std::string, double> p = {{"l1", 0.25}, {"m1", 2.0}};
  EXPECT_DOUBLE_EQ(parse_expr("-pi/2").evaluate(p), -M_PI / 2);
  EXPECT_DOUBLE_EQ(parse_expr("l1/2").evaluate(p), 0.125);
  EXPECT_DOUBLE_EQ(parse_expr("2*m1*l1^2/12").evaluate(p), 2 * 2.0 * 0.0625 / 12);
  EXPECT_DOUBLE_EQ(parse_expr("sqrt(2)/2").evaluate(p), std::sqrt(2.0) / 2);
  EXPECT_DOUBLE_EQ(parse_expr(" cos(pi) + sin(0) ").evaluate(p), -1.0);
  EXPECT_DOUBLE_EQ(parse_expr("1.5e-3").evaluate(p), 1.5e-3);
}

TEST(Expressions, RejectsEverythingElse) {
  for (const char* text : {"system(\"x\")", "a;b", "1+", "__import__(\"os\")", "exp(1)", "int",
                           "return", "sin", "pi(2)", "1 2", "l1 ** 2", "\"x\"", "$(ls)", "", "(1"})
    EXPECT_THROW(parse_expr(text), ExprError) << text;
  try {
    parse_expr("1+");
  } catch (const ExprError& e) {
    EXPECT_EQ(e.column, 3);
  }
  EXPECT_FALSE(is_identifier("pi"));
  EXPECT_FALSE(is_identifier("double"));
  EXPECT_TRUE(is_identifier("l1"));
}

// ---------------------------------------------------------------- messages, angles, --param

TEST(Messages, ListIndicesSayTheyCountFromOne) {
  expect_rejected(with_link_value("a", "1+"), 8, "links[1].a",
                  "field 'links[1].a' (lists count from 1): ");
}

TEST(Messages, AnUnknownFunctionListsTheAcceptedOnes) {
  expect_rejected(with_link_value("a", "tan(0.5)"), 8, "links[1].a",
                  "unknown function 'tan'; the functions an expression may use are sqrt, sin and "
                  "cos at column 1");
  expect_rejected(with_link_value("a", "2 * exp (1)"), 8, "links[1].a", "unknown function 'exp'");
}

TEST(Messages, ATabInTheIndentationNamesItsLine) {
  for (const std::string& text :
       {std::string("name: arm\ngravity: [0, 0, -9.81]\nlinks:\n\t- joint: revolute\n"),
        base.substr(0, base.find("    a: 0.5")) + "\ta: 0.5\n"}) {
    try {
      load_model_text(text, "bad.yaml");
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const ModelError& e) {
      EXPECT_EQ(e.line, text.find("\t- ") != std::string::npos ? 4 : 8) << e.what();
      EXPECT_NE(
          std::string(e.what()).find("a tab in the indentation; YAML indents with spaces only"),
          std::string::npos)
          << e.what();
    }
  }
}

// `angles: degrees` gives the same arm as radians (docs/methods.md §1): alpha, theta and revolute
// limits are converted, lengths and prismatic limits are not.
TEST(Angles, DegreesAreTheSameArmAsRadians) {
  const std::string rows =
      "links:\n"
      "  - {joint: revolute, a: 0.3, alpha: ALPHA1, d: 0.1, theta: THETA1, mass: 1, com: [0, 0, 0],"
      " inertia: [0.1, 0.1, 0.1], limits: [LOW, HIGH]}\n"
      "  - {joint: prismatic, a: 0, alpha: ALPHA2, d: 0.2, theta: 0, mass: 1, com: [0, 0, 0],"
      " inertia: [0.1, 0.1, 0.1], limits: [0, 0.5]}\n";
  const auto text = [&](const std::vector<std::pair<std::string, std::string>>& values,
                        const std::string& head) {
    std::string t = "name: arm\ngravity: [0, 0, -9.81]\n" + head + rows;
    for (const auto& [key, value] : values) t.replace(t.find(key), key.size(), value);
    return t;
  };
  std::vector<std::string> warnings;
  const Model degrees = load_model_text(
      text({{"ALPHA1", "90"}, {"THETA1", "30"}, {"LOW", "-90"}, {"HIGH", "120"}, {"ALPHA2", "-45"}},
           "angles: degrees\n"),
      "deg.yaml", &warnings);
  EXPECT_TRUE(warnings.empty());
  const Model radians = load_model_text(text({{"ALPHA1", "pi/2"},
                                              {"THETA1", "pi/6"},
                                              {"LOW", "-pi/2"},
                                              {"HIGH", "2*pi/3"},
                                              {"ALPHA2", "-pi/4"}},
                                             ""),
                                        "rad.yaml");
  const NumericModel d = evaluate_model(degrees), r = evaluate_model(radians);
  EXPECT_NEAR(d.links[0].alpha, M_PI / 2, 1e-15);
  EXPECT_NEAR(d.links[0].theta, M_PI / 6, 1e-15);
  EXPECT_NEAR(d.links[1].alpha, -M_PI / 4, 1e-15);
  EXPECT_EQ(d.links[0].a, 0.3);
  EXPECT_NEAR(*degrees.links[0].q_min, -M_PI / 2, 1e-15);
  EXPECT_NEAR(*degrees.links[0].q_max, 2 * M_PI / 3, 1e-15);
  EXPECT_EQ(*degrees.links[1].q_max, 0.5);  // prismatic: metres either way
  test::RandomStates states;
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd q = states.vector(2, 1.0);
    EXPECT_LT((end_point(d, q) - end_point(r, q)).norm(), 1e-15);
  }
  expect_rejected(base + "angles: grads\n", 12, "angles",
                  "unknown angle unit 'grads'; expected radians or degrees");
}

TEST(Angles, ARadianAngleBeyondTwoPiAsksWhetherItIsDegrees) {
  std::vector<std::string> warnings;
  load_model_text(with_link_value("alpha", "90"), "bad.yaml", &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0],
            "bad.yaml: links[1].alpha (line 9) is 90 rad, more than 2 pi in magnitude: did you "
            "mean degrees? (set angles: degrees)");
  warnings.clear();
  load_model_text(with_link_value("theta", "-2*pi") + "angles: radians\n", "bad.yaml", &warnings);
  EXPECT_TRUE(warnings.empty());  // exactly 2 pi is a whole turn, not a mistake
  load_model_text(with_link_value("theta", "-6.3"), "bad.yaml", &warnings);
  EXPECT_EQ(warnings.size(), 1u);
}

TEST(Parameters, WithParametersChangesTheValuesInUseAndChecksThem) {
  const Model file = load_model(robot_path("planar2r"));
  const Model longer = with_parameters(file, {{"l1", 0.5}, {"m2", 3}});
  const NumericModel n = evaluate_model(longer);
  EXPECT_EQ(n.links[0].a, 0.5);
  EXPECT_EQ(n.links[0].com.x(), -0.25);
  EXPECT_EQ(n.links[1].mass, 3);
  EXPECT_NEAR(n.links[0].inertia(2, 2), 1.0 * 0.5 * 0.5 / 12, 1e-16);
  EXPECT_EQ(longer.parameters[0].value, 0.5);
  EXPECT_EQ(longer.parameters[0].file_value,
            0.25);  // the generated Params default stays the file's
  EXPECT_EQ(longer.sha256, file.sha256);
  EXPECT_EQ(evaluate_model(file).links[0].a, 0.25);
  try {
    with_parameters(file, {{"l3", 1}});
    ADD_FAILURE() << "accepted l3";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown parameter 'l3'; planar2r has l1, l2, m1, m2");
  }
  try {
    with_parameters(file, {{"m1", -1}});
    ADD_FAILURE() << "accepted m1 = -1";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.field, "links[1].mass");
    EXPECT_GT(e.line, 0);
    EXPECT_NE(
        std::string(e.what()).find("negative mass -1 kg; expected a mass >= 0 (with m1 = -1)"),
        std::string::npos)
        << e.what();
  }
  const Model root =
      load_model_text(with_link_value("a", "sqrt(l1)") + "parameters: {l1: 1}\n", "p.yaml");
  EXPECT_THROW(with_parameters(root, {{"l1", -1}}), ModelError);  // sqrt(-1): not finite
}

// ---------------------------------------------------------------- SHA-256

TEST(Sha256, Fips180Vectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PaddingBoundaries) {
  // Reference digests from Python's hashlib: lengths around the 56- and 64-byte boundaries.
  const std::pair<int, const char*> cases[] = {
      {55, "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318"},
      {56, "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a"},
      {63, "7d3e74a05d7db15bce4ad9ec0658ea98e3f06eeecf16b4c6fff2da457ddc2f34"},
      {64, "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb"},
      {65, "635361c48bb9eab14198e76ea8ab7f1a41685d6ad62aa9146d301d4f17eb0ae0"},
      {120, "2f3d335432c70b580af0e8e1b3674a7c020d683aa5f73aaaedfdc55af904c21c"}};
  for (const auto& [n, digest] : cases) EXPECT_EQ(sha256_hex(std::string(n, 'a')), digest) << n;
  std::string all_bytes;
  for (int b = 0; b < 256; ++b) all_bytes += static_cast<char>(b);
  EXPECT_EQ(sha256_hex(all_bytes),
            "40aff2e9d2d8922e47afd4648e6967497158785fbd1da870e7110266bf944880");
}

}  // namespace
}  // namespace dhgen
