// The generated kernels behind the Kernels interface: a kernel table (compiled in, or
// loaded from a shared library) plus the parameter values it is called with.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "kernel_abi.h"
#include "kernels.hpp"
#include "model.hpp"

namespace dhgen {

class GeneratedKernels : public Kernels {
 public:
  /// `params` in the table's order; empty means the model file's values.
  /// `keep_alive` holds whatever owns the table's code (a loaded library), if anything.
  GeneratedKernels(const dhgen_kernel_table* table, std::vector<double> params = {},
                   std::shared_ptr<void> keep_alive = nullptr);

  std::string backend() const override { return "generated"; }
  int dof() const override { return table_->dof; }
  int task_rows() const override { return table_->task_rows; }
  int frame_count() const override { return table_->frame_count; }
  /// As the generator found them, at the model file's parameter values (docs/methods.md §8).
  const std::vector<int>& base_columns() const override { return base_columns_; }
  const dhgen_kernel_table& table() const { return *table_; }
  /// A closed form solved at the model file's parameter values (a task-reduced arm whose
  /// lengths are named parameters, docs/methods.md §3) is not these kernels' at other values.
  bool has_inverse_kinematics() const override;
  std::string ik_structure() const override;
  void inverse_kinematics(const double* pose, const double* free_joints, double* solutions,
                          int* out_count, int* flags) const override;
  /// The same kernels at other parameter values (table order), sharing the table and whatever
  /// keeps its code loaded: nothing is loaded or compiled again (design sweeps).
  std::unique_ptr<Kernels> with_params(std::vector<double> params) const {
    return std::make_unique<GeneratedKernels>(table_, std::move(params), keep_alive_);
  }

#define DHGEN_OVERRIDE_KERNEL(name, inputs, ...)              \
  void name(DHGEN_ARGS_##inputs) const override;              \
  void name##_sincos(DHGEN_SINCOS_ARGS_##inputs) const override;
  DHGEN_KERNELS(DHGEN_OVERRIDE_KERNEL)
#undef DHGEN_OVERRIDE_KERNEL

 protected:
  /// The table's name_batch entry points: W states a lane (kernel_abi.h).
  void batch(std::size_t index, std::ptrdiff_t count, const double* q, const double* qd,
             const double* qdd, double* out) const override;

 private:
  const dhgen_kernel_table* table_;
  std::vector<double> params_;
  std::vector<int> base_columns_;
  std::shared_ptr<void> keep_alive_;
};

/// The compiled-in kernels of `model`, if its file is the one they were generated from
/// (same name and sha256); throws std::runtime_error saying why not otherwise.
std::unique_ptr<Kernels> bundled_kernels(const Model& model, std::vector<double> params = {});

}  // namespace dhgen
