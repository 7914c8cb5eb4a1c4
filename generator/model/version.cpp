#include "version.hpp"
namespace dhgen {
const char* generator_version() { return DHGEN_VERSION; }
}  // namespace dhgen
