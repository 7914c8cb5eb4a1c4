/* The C entry points of a generated kernel library.
 *
 * Every generated robot exports one table, `dhgen_<robot>_kernels()`, so that a library built
 * on demand can be loaded with dlopen and used through plain pointers (docs/design.md). Every
 * kernel has the same signature; inputs it does not use may be null. Every generated header
 * holds a copy of this file, so that the generated sources compile with nothing but Eigen.
 *   q, qd, qdd: joint positions, rates, accelerations (dof each)
 *   params:     values of the model's named parameters, in declaration order (param_count);
 *               null means the model file's values (param_defaults)
 *   out:        caller-owned output, sized and laid out as runtime/kernels.hpp documents
 */
#ifndef DHGEN_KERNEL_ABI_H
#define DHGEN_KERNEL_ABI_H

#ifdef __cplusplus
extern "C" {
#endif

#define DHGEN_KERNEL_ABI_VERSION 1

typedef void (*dhgen_kernel_fn)(const double* q, const double* qd, const double* qdd,
                                const double* params, double* out);

typedef struct dhgen_kernel_table {
  int abi_version;           /* DHGEN_KERNEL_ABI_VERSION */
  const char* robot;         /* model name */
  const char* generator;     /* generator version that emitted it */
  const char* model_sha256;  /* of the model file it was generated from */
  int dof, task_rows, frame_count, param_count;
  const char* const* param_names;
  const double* param_defaults;
  dhgen_kernel_fn fk, frames, jacobian, jacobian_geometric, jacobian_dot, mass_matrix,
      coriolis, gravity, inverse_dynamics, kinetic_energy, potential_energy;
} dhgen_kernel_table;

typedef const dhgen_kernel_table* (*dhgen_table_fn)(void);

#ifdef __cplusplus
}
#endif

#endif
