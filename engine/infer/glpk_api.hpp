#pragma once
// GLPK's functions for the exact MAP (map_ilp.cpp), loaded with dlopen the first time an exact
// MAP runs: linking GLPK made every ksmc command load it and its six libraries (gmp, amd,
// colamd, suitesparseconfig, ltdl, z) at start (docs/startup.md). glpk.h only declares them.
#include <glpk.h>

namespace ksmc::engine::infer_detail {

struct GlpkApi {
  decltype(&::glp_create_prob) create_prob = nullptr;
  decltype(&::glp_delete_prob) delete_prob = nullptr;
  decltype(&::glp_set_obj_dir) set_obj_dir = nullptr;
  decltype(&::glp_add_cols) add_cols = nullptr;
  decltype(&::glp_add_rows) add_rows = nullptr;
  decltype(&::glp_set_col_kind) set_col_kind = nullptr;
  decltype(&::glp_set_col_bnds) set_col_bnds = nullptr;
  decltype(&::glp_set_row_bnds) set_row_bnds = nullptr;
  decltype(&::glp_set_obj_coef) set_obj_coef = nullptr;
  decltype(&::glp_set_mat_row) set_mat_row = nullptr;
  decltype(&::glp_init_smcp) init_smcp = nullptr;
  decltype(&::glp_simplex) simplex = nullptr;
  decltype(&::glp_get_status) get_status = nullptr;
  decltype(&::glp_get_obj_val) get_obj_val = nullptr;
  decltype(&::glp_init_iocp) init_iocp = nullptr;
  decltype(&::glp_intopt) intopt = nullptr;
  decltype(&::glp_ios_terminate) ios_terminate = nullptr;
  decltype(&::glp_mip_status) mip_status = nullptr;
  decltype(&::glp_mip_col_val) mip_col_val = nullptr;
  decltype(&::glp_get_num_rows) get_num_rows = nullptr;
};

/// Loads GLPK (its shared library by the soname it was built against, KSMC_GLPK_SONAME) and
/// returns its functions; the library stays loaded until the process exits. Throws
/// InferenceError naming the library and the loader's reason when it is missing.
[[nodiscard]] GlpkApi load_glpk();

}  // namespace ksmc::engine::infer_detail
