// SHA-256 (FIPS 180-4) of a byte string, as lower-case hex: the model file's fingerprint in
// generated banners and in the kernel cache key.
#pragma once

#include <string>

namespace dhgen {
std::string sha256_hex(const std::string& bytes);
}
