// Simplification: trigonometric identities applied to one expanded expression.
//
// GiNaC has no trigonometric simplification of its own. The derivation already keeps
// twists exact and forms angle sums of parallel joints directly (derive.cpp); what remains
// is the Pythagorean identity, applied wherever it makes an expression smaller.
#pragma once

#include <ginac/ginac.h>

namespace dhgen {

/// `e` with sin(x)^2 replaced by 1 - cos(x)^2 (or cos(x)^2 by 1 - sin(x)^2) for each angle
/// x, whichever gives the fewest terms; `e` itself when neither helps.
GiNaC::ex simplify_trig(const GiNaC::ex& e);

/// `e` with each pair of terms c r cos x cos y - c r sin x sin y written as c r cos(x + y),
/// and c r sin x cos y + c r cos x sin y as c r sin(x + y), until no such pair is left: the
/// angle sums a closed form reads best with (the LaTeX document; the generated code keeps the
/// expanded products, which share their sines and cosines). Expanded; equal in value to `e`.
GiNaC::ex contract_angle_sums(const GiNaC::ex& e);

/// Number of nodes of the expression tree: the size simplification minimises.
std::size_t expression_size(const GiNaC::ex& e);

}  // namespace dhgen
