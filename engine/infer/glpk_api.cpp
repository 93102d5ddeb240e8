#include "engine/infer/glpk_api.hpp"

#include <dlfcn.h>

#include <string>

#include "engine/infer/inference.hpp"

#ifndef KSMC_GLPK_SONAME
#define KSMC_GLPK_SONAME "libglpk.so.40"
#endif

namespace ksmc::engine::infer_detail {
namespace {

template <typename F>
void bind(void* handle, const char* name, F& f) {
  f = reinterpret_cast<F>(dlsym(handle, name));
  if (f == nullptr)
    throw InferenceError(std::string("exact MAP: GLPK (" KSMC_GLPK_SONAME ") has no ") + name);
}

}  // namespace

GlpkApi load_glpk() {
  // dlopen counts references: a second call returns the loaded library; it is never closed.
  void* h = dlopen(KSMC_GLPK_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (h == nullptr) {
    const char* why = dlerror();
    throw InferenceError(std::string("exact MAP needs GLPK: cannot load " KSMC_GLPK_SONAME ": ") +
                         (why != nullptr ? why : "unknown reason"));
  }
  GlpkApi g;
  bind(h, "glp_create_prob", g.create_prob);
  bind(h, "glp_delete_prob", g.delete_prob);
  bind(h, "glp_set_obj_dir", g.set_obj_dir);
  bind(h, "glp_add_cols", g.add_cols);
  bind(h, "glp_add_rows", g.add_rows);
  bind(h, "glp_set_col_kind", g.set_col_kind);
  bind(h, "glp_set_col_bnds", g.set_col_bnds);
  bind(h, "glp_set_row_bnds", g.set_row_bnds);
  bind(h, "glp_set_obj_coef", g.set_obj_coef);
  bind(h, "glp_set_mat_row", g.set_mat_row);
  bind(h, "glp_init_smcp", g.init_smcp);
  bind(h, "glp_simplex", g.simplex);
  bind(h, "glp_get_status", g.get_status);
  bind(h, "glp_get_obj_val", g.get_obj_val);
  bind(h, "glp_init_iocp", g.init_iocp);
  bind(h, "glp_intopt", g.intopt);
  bind(h, "glp_ios_terminate", g.ios_terminate);
  bind(h, "glp_mip_status", g.mip_status);
  bind(h, "glp_mip_col_val", g.mip_col_val);
  bind(h, "glp_get_num_rows", g.get_num_rows);
  return g;
}

}  // namespace ksmc::engine::infer_detail
