// What printer.cpp (expressions) and printer_kernel.cpp (a kernel's statements) share:
// which expressions are constants, sines and cosines. Internal to the printer.
#pragma once

#include <ginac/ginac.h>

#include <stdexcept>

namespace dhgen::printing {

inline double to_double(const GiNaC::ex& e) {
  const GiNaC::numeric value = GiNaC::ex_to<GiNaC::numeric>(e.evalf());
  if (!value.is_real()) throw std::domain_error("a constant of the generated code is not real");
  return value.to_double();
}

/// Constants stay exact through derivation (sqrt(2), cos(1/10)) and become numbers here.
inline bool is_constant(const GiNaC::ex& e) {
  for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
    if (GiNaC::is_a<GiNaC::symbol>(*it)) return false;
  return true;
}

inline bool is_trig(const GiNaC::ex& e) {
  return GiNaC::is_the_function<GiNaC::sin_SERIAL>(e) ||
         GiNaC::is_the_function<GiNaC::cos_SERIAL>(e);
}

}  // namespace dhgen::printing
