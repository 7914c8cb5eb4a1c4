#pragma once
namespace dhgen {
/// Version of the generator, written into every generated banner and cache key.
const char* generator_version();
}
