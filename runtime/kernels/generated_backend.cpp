#include "kernels/generated_backend.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>

#include "kernels/bundled.hpp"

namespace dhgen {

GeneratedKernels::GeneratedKernels(const dhgen_kernel_table* table, std::vector<double> params,
                                   std::shared_ptr<void> keep_alive)
    : table_(table),
      params_(std::move(params)),
      keep_alive_(std::move(keep_alive)) {
  if (table_->abi_version != DHGEN_KERNEL_ABI_VERSION)
    throw std::runtime_error(std::string("kernels of ") + table_->robot + " have ABI version " +
                             std::to_string(table_->abi_version) + ", expected " +
                             std::to_string(DHGEN_KERNEL_ABI_VERSION));
  require_joint_count(table_->robot, table_->dof);
  base_columns_.assign(table_->base_columns, table_->base_columns + table_->base_count);
  if (params_.empty())
    params_.assign(table_->param_defaults, table_->param_defaults + table_->param_count);
  if (static_cast<int>(params_.size()) != table_->param_count)
    throw std::invalid_argument(std::string(table_->robot) + " has " +
                                std::to_string(table_->param_count) + " parameters, got " +
                                std::to_string(params_.size()));
}

// Each kernel calls its entry of the table with the inputs it takes and null for the others.
#define DHGEN_TABLE_ARGS_Q q, nullptr, nullptr
#define DHGEN_TABLE_ARGS_QD q, qd, nullptr
#define DHGEN_TABLE_ARGS_QDD q, qd, qdd
#define DHGEN_TABLE_RATES_Q nullptr, nullptr
#define DHGEN_TABLE_RATES_QD qd, nullptr
#define DHGEN_TABLE_RATES_QDD qd, qdd
#define DHGEN_FORWARD_KERNEL(name, inputs, ...)                                        \
  void GeneratedKernels::name(DHGEN_ARGS_##inputs) const {                             \
    table_->name(DHGEN_TABLE_ARGS_##inputs, params_.data(), out);                      \
  }                                                                                    \
  void GeneratedKernels::name##_sincos(DHGEN_SINCOS_ARGS_##inputs) const {             \
    table_->name##_sincos(q, sin_q, cos_q, DHGEN_TABLE_RATES_##inputs, params_.data(), out); \
  }
DHGEN_KERNELS(DHGEN_FORWARD_KERNEL)
#undef DHGEN_FORWARD_KERNEL

void GeneratedKernels::batch(std::size_t index, std::ptrdiff_t count, const double* q,
                             const double* qd, const double* qdd, double* out) const {
  const dhgen_kernel_batch_fn entries[] = {
#define DHGEN_BATCH_ENTRY(name, ...) table_->name##_batch,
      DHGEN_KERNELS(DHGEN_BATCH_ENTRY)
#undef DHGEN_BATCH_ENTRY
  };
  if (index >= std::size(entries)) throw std::out_of_range("no kernel " + std::to_string(index));
  entries[index](static_cast<long>(count), q, qd, qdd, params_.data(), out);
}

bool GeneratedKernels::has_inverse_kinematics() const {
  if (!table_->inverse_kinematics) return false;
  const bool at_file_values =  // generator/inverse_kinematics.cpp's summary says so
      std::string(table_->ik_structure).find("at the model file's parameter values") !=
      std::string::npos;
  return !at_file_values ||
         std::equal(params_.begin(), params_.end(), table_->param_defaults);
}

std::string GeneratedKernels::ik_structure() const {
  if (table_->inverse_kinematics && !has_inverse_kinematics())
    return "numeric only (the closed form is solved at the model file's parameter values, and "
           "these kernels' differ)";
  return table_->ik_structure;
}

void GeneratedKernels::inverse_kinematics(const double* pose, const double* free_joints,
                                          double* solutions, int* out_count, int* flags) const {
  if (!has_inverse_kinematics())
    return Kernels::inverse_kinematics(pose, free_joints, solutions, out_count, flags);
  table_->inverse_kinematics(pose, free_joints, solutions, out_count, flags);
}

std::unique_ptr<Kernels> bundled_kernels(const Model& model, std::vector<double> params) {
  const dhgen_kernel_table* table = find_bundled(model.name);
  if (!table)
    throw std::runtime_error("no generated kernels for '" + model.name +
                             "' are compiled in (bundled: run `dhgen generate` for others)");
  if (model.sha256 != table->model_sha256)
    throw std::runtime_error("the compiled-in kernels of '" + model.name +
                             "' were generated from " + "a different model file (sha256 " +
                             table->model_sha256 + ", " + model.source + " has " + model.sha256 +
                             ")");
  return std::make_unique<GeneratedKernels>(table, std::move(params));
}

}  // namespace dhgen
