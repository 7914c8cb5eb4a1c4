#include "generated_backend.hpp"

#include <stdexcept>

#include "bundled.hpp"

namespace dhgen {

GeneratedKernels::GeneratedKernels(const dhgen_kernel_table* table, std::vector<double> params,
                                   std::shared_ptr<void> keep_alive)
    : table_(table), params_(std::move(params)), keep_alive_(std::move(keep_alive)) {
  if (table_->abi_version != DHGEN_KERNEL_ABI_VERSION)
    throw std::runtime_error(std::string("kernels of ") + table_->robot + " have ABI version " +
                             std::to_string(table_->abi_version) + ", expected " +
                             std::to_string(DHGEN_KERNEL_ABI_VERSION));
  if (params_.empty()) params_.assign(table_->param_defaults, table_->param_defaults + table_->param_count);
  if (static_cast<int>(params_.size()) != table_->param_count)
    throw std::invalid_argument(std::string(table_->robot) + " has " +
                                std::to_string(table_->param_count) + " parameters, got " +
                                std::to_string(params_.size()));
}

void GeneratedKernels::fk(const double* q, double* out) const {
  table_->fk(q, nullptr, nullptr, params_.data(), out);
}
void GeneratedKernels::frames(const double* q, double* out) const {
  table_->frames(q, nullptr, nullptr, params_.data(), out);
}
void GeneratedKernels::jacobian(const double* q, double* out) const {
  table_->jacobian(q, nullptr, nullptr, params_.data(), out);
}
void GeneratedKernels::jacobian_geometric(const double* q, double* out) const {
  table_->jacobian_geometric(q, nullptr, nullptr, params_.data(), out);
}
void GeneratedKernels::jacobian_dot(const double* q, const double* qd, double* out) const {
  table_->jacobian_dot(q, qd, nullptr, params_.data(), out);
}
void GeneratedKernels::mass_matrix(const double* q, double* out) const {
  table_->mass_matrix(q, nullptr, nullptr, params_.data(), out);
}
void GeneratedKernels::coriolis(const double* q, const double* qd, double* out) const {
  table_->coriolis(q, qd, nullptr, params_.data(), out);
}
void GeneratedKernels::gravity(const double* q, double* out) const {
  table_->gravity(q, nullptr, nullptr, params_.data(), out);
}
void GeneratedKernels::inverse_dynamics(const double* q, const double* qd, const double* qdd,
                                        double* out) const {
  table_->inverse_dynamics(q, qd, qdd, params_.data(), out);
}
void GeneratedKernels::kinetic_energy(const double* q, const double* qd, double* out) const {
  table_->kinetic_energy(q, qd, nullptr, params_.data(), out);
}
void GeneratedKernels::potential_energy(const double* q, double* out) const {
  table_->potential_energy(q, nullptr, nullptr, params_.data(), out);
}

std::unique_ptr<Kernels> bundled_kernels(const Model& model, std::vector<double> params) {
  const dhgen_kernel_table* table = find_bundled(model.name);
  if (!table)
    throw std::runtime_error("no generated kernels for '" + model.name +
                             "' are compiled in (bundled: run `dhgen generate` for others)");
  if (model.sha256 != table->model_sha256)
    throw std::runtime_error("the compiled-in kernels of '" + model.name + "' were generated from " +
                             "a different model file (sha256 " + table->model_sha256 + ", " +
                             model.source + " has " + model.sha256 + ")");
  return std::make_unique<GeneratedKernels>(table, std::move(params));
}

}  // namespace dhgen
