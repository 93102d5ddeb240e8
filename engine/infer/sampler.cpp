// The skeleton shared by MC-SAT and Gibbs: plan, exact components, chains, result.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "engine/infer/chains.hpp"

namespace ksmc::engine::infer_detail {

InferenceResult run_sampler(const GroundNetwork& net, const SamplerOptions& options,
                            const std::string& method, const std::string& what,
                            const PlanChainFactory& factory) {
  const auto t0 = std::chrono::steady_clock::now();
  const SamplingPlan plan = make_plan(net, options.exact_below_bits);
  InferenceResult result;
  result.method = method;
  result.marginals = plan.exact_marginals;
  result.chains = options.chains;
  result.criterion_rhat = options.max_rhat;
  result.criterion_ess = options.min_ess;
  result.criterion_std_error = options.target_error;
  if (plan.atoms.empty()) {
    result.message = "every connected component solved exactly; no sampling needed";
  } else {
    SamplingOutcome out =
        run_chains(options, net.num_atoms(), plan.atoms, plan.query_atoms,
                   [&](std::uint32_t, std::uint64_t seed) { return factory(plan, seed); });
    for (std::uint32_t a : plan.atoms) result.marginals[a] = out.mean[a];
    result.samples = out.samples;
    result.rhat = out.rhat;
    result.min_ess = out.min_ess;
    result.max_std_error = out.max_std_error;
    result.converged = out.converged;
    result.diagnostics = std::move(out.diagnostics);
    result.stopped_early = out.stopped_early;
    result.cancelled = out.cancelled;
    result.message = std::to_string(out.samples) + " " + what + " in " +
                     std::to_string(out.chains) + " chain(s)" + plan_note(plan);
    if (out.burn_in_cut) {
      result.message += "; burn-in cut to " + std::to_string(out.shortest_burn_in) +
                        " step(s) by the time bound (early samples may still reflect the start)";
    }
    if (out.stopped_early) result.message += "; stopped early (" + out.stop_reason + ")";
    if (out.at_max_samples && !out.converged) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "; convergence criteria not met at max_samples (largest standard error "
                    "%.4f, target %g; R-hat %.3f)",
                    out.max_std_error, options.target_error, out.rhat);
      result.message += buf;
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace ksmc::engine::infer_detail
