// Placeholder until the loader lands (being written now); it rejects every file.
#include "model.hpp"

namespace dhgen {
Model load_model_text(const std::string&, const std::string& source, std::vector<std::string>*) {
  throw ModelError(source, 0, "", "model loading is not implemented yet");
}
Model load_model(const std::string& path, std::vector<std::string>* warnings) {
  return load_model_text("", path, warnings);
}
}  // namespace dhgen
