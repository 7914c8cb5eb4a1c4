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

/// Number of nodes of the expression tree: the size simplification minimises.
std::size_t expression_size(const GiNaC::ex& e);

}  // namespace dhgen
