// Placeholder until the implementation lands.
#include "sha256.hpp"
namespace dhgen {
std::string sha256_hex(const std::string&) { return "0"; }
}
