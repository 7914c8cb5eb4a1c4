// libFuzzer entry point for the model loader and the chain builder: any bytes must end in a
// valid chain or in a ModelError that names a line; anything else (another exception, a
// crash, a sanitizer report, a hang) is a finding. Built as `fuzz_model` with clang
// (-DDHGEN_BUILD_FUZZERS=ON) and, with replay_main.cpp, as `fuzz_model_replay`, which ctest
// runs on every input under tests/hostile/.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "chain.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const dhgen::Chain chain = dhgen::build_chain(dhgen::load_model_text(text, "fuzz.yaml"));
    std::printf("valid model: %zu bodies\n", chain.bodies.size());
  } catch (const dhgen::ModelError& e) {
    if (e.line <= 0 && e.message.find("larger than 1 MiB") == std::string::npos) {
      std::fprintf(stderr, "error without a line: %s\n", e.what());
      std::abort();
    }
    std::printf("located error: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not a model error: %s\n", e.what());
    std::abort();
  }
  return 0;
}
