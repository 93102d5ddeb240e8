#pragma once
/// Running independent Markov chains on threads, pooling their samples, and convergence figures
/// (Gelman-Rubin R-hat across chains, effective sample size by batch means).

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/infer/inference.hpp"
#include "engine/infer/plan.hpp"

namespace ksmc::engine::infer_detail {

/// One chain of a sampler. step() advances it by one sample; current() gives the value of each
/// atom in that sample: an indicator, or a Rao-Blackwellized conditional probability.
class Chain {
 public:
  virtual ~Chain() = default;
  virtual void step() = 0;
  /// Indexed by atom; only the tracked atoms are read.
  [[nodiscard]] virtual std::span<const double> current() const = 0;
};

/// Builds chain `chain` with its own seed; called on the worker thread that runs it.
using ChainFactory = std::function<std::unique_ptr<Chain>(std::uint32_t chain, std::uint64_t seed)>;

struct SamplingOutcome {
  std::vector<double> mean;   ///< per atom; only tracked atoms are set
  std::uint64_t samples = 0;  ///< kept samples over all chains
  std::uint32_t chains = 0;
  double rhat = std::numeric_limits<double>::quiet_NaN();
  double min_ess = std::numeric_limits<double>::quiet_NaN();
  double max_std_error = std::numeric_limits<double>::quiet_NaN();  ///< pooled, over diagnosed
  /// Per diagnosed atom, in the order given; ok = meets the criteria of the options.
  std::vector<AtomDiagnostics> diagnostics;
  bool converged = false;  ///< every diagnosed atom ok (true when nothing is diagnosed)
  bool stopped_early = false;
  bool at_max_samples = false;  ///< automatic stop: the chains reached max_samples
  bool cancelled = false;
  std::string stop_reason;  ///< "time bound" or "cancelled"
  /// The burn-in reached a quarter of the time bound and ended there (shortest_burn_in: the
  /// fewest steps a chain discarded).
  bool burn_in_cut = false;
  std::uint64_t shortest_burn_in = std::numeric_limits<std::uint64_t>::max();
  double seconds = 0;
};

/// Runs options.chains chains (burn_in + samples steps each, or the automatic stop of
/// SamplerOptions::samples = 0) on min(threads, chains) threads. The chains advance together in
/// rounds; the automatic stop looks at the pooled convergence figures at check points that
/// depend on the sample count only (min_samples, then every 1/8 more).
/// Chain k gets seed derive_seed(options.seed, k), so results depend on the seed only, not on the
/// thread count (unless a time bound or cancel stops chains early). R-hat and ESS are computed
/// over `diagnosed` atoms (a subset of `tracked`). Throws InferenceError when stopped before
/// any sample was kept, or rethrows the first exception of a chain.
SamplingOutcome run_chains(const SamplerOptions& options, std::size_t num_atoms,
                           std::span<const std::uint32_t> tracked,
                           std::span<const std::uint32_t> diagnosed, const ChainFactory& factory);

/// Builds one chain of a sampler over the sampled part of `plan`, with its own seed.
using PlanChainFactory =
    std::function<std::unique_ptr<Chain>(const SamplingPlan& plan, std::uint64_t seed)>;

/// What every sampler does around its chains: the plan (small components solved exactly, unit
/// propagation of the hard clauses), run_chains on the rest, and the result with its convergence
/// figures and a message naming `what` was drawn (e.g. "MC-SAT samples").
InferenceResult run_sampler(const GroundNetwork& net, const SamplerOptions& options,
                            const std::string& method, const std::string& what,
                            const PlanChainFactory& factory);

}  // namespace ksmc::engine::infer_detail
