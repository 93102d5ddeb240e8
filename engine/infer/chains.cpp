#include "engine/infer/chains.hpp"

#include <algorithm>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cmath>
#include <exception>
#include <thread>

#include "engine/infer/rng.hpp"
#include "engine/infer/world_state.hpp"

namespace ksmc::engine::infer_detail {
namespace {

using Clock = std::chrono::steady_clock;

// Batch means with a fixed number of batch slots: when all kMaxBatches are full, neighbours are
// merged and the batch size doubles, so a chain of unknown length keeps 20-40 batches.
constexpr std::uint32_t kMaxBatches = 40;
// Automatic stop: after min_samples, the criteria are checked again every 1/8 more samples (at
// least kMinCheckStep), so a run draws at most about 1/8 more than it needed.
constexpr std::uint64_t kMinCheckStep = 100;
constexpr double kRoundSeconds = 0.02;     // chains meet about this often (progress, stop)
constexpr double kProgressSeconds = 0.25;  // progress calls at most this often
constexpr double kBurnInShare = 0.25;      // of a time bound, at most, for the burn-in

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct ChainRecord {
  std::unique_ptr<Chain> chain;
  // Per tracked position: sums of (value - shift) and its square, shift = the first kept value
  // (values near 1 - 1e-8 would lose their variance to cancellation in plain sums of squares).
  std::vector<double> shift, sum, sumsq;
  // kMaxBatches x diagnosed: sums over each batch of (value - shift), in float: 40 batches of
  // 44,806 atoms in doubles were 14 MB a chain (issue 18). Sums of deviations keep the digits
  // that the variance of the batch means needs (values near 1 - 1e-8 deviate by ~1e-9).
  std::vector<float> batch;
  std::vector<double> diag_values;
  std::uint32_t full = 0;  // completed batches
  std::uint64_t batch_size = 1, in_batch = 0;
  std::uint64_t steps = 0, kept = 0;
  bool stopped = false;
  std::exception_ptr error;

  [[nodiscard]] double mean(std::size_t i) const {
    return shift[i] + sum[i] / static_cast<double>(kept);
  }
  [[nodiscard]] double var(std::size_t i) const {
    const auto n = static_cast<double>(kept);
    return std::max(0.0, (sumsq[i] - sum[i] * sum[i] / n) / (n - 1));
  }

  void add_to_batch(std::span<const double> values) {
    float* row = batch.data() + static_cast<std::size_t>(full) * values.size();
    for (std::size_t j = 0; j < values.size(); ++j) row[j] += static_cast<float>(values[j]);
    if (++in_batch < batch_size) return;
    in_batch = 0;
    if (++full < kMaxBatches) return;
    const std::size_t d = values.size();
    for (std::uint32_t b = 0; b < kMaxBatches / 2; ++b) {
      for (std::size_t j = 0; j < d; ++j) {
        batch[b * d + j] = batch[2 * b * d + j] + batch[(2 * b + 1) * d + j];
      }
    }
    std::fill(batch.begin() + static_cast<std::ptrdiff_t>(kMaxBatches / 2 * d), batch.end(), 0.0F);
    full = kMaxBatches / 2;
    batch_size *= 2;
  }

  // Variance of the batch means of diagnosed position j (0 with fewer than 2 batches).
  [[nodiscard]] double batch_variance(std::size_t j, std::size_t d) const {
    if (full < 2) return 0;
    const auto bs = static_cast<double>(batch_size);
    double m = 0;
    for (std::uint32_t b = 0; b < full; ++b) m += static_cast<double>(batch[b * d + j]) / bs;
    m /= full;
    double s = 0;
    for (std::uint32_t b = 0; b < full; ++b) {
      const double x = static_cast<double>(batch[b * d + j]) / bs - m;
      s += x * x;
    }
    return s / (full - 1);
  }
};

double variance(std::span<const double> x) {
  if (x.size() < 2) return 0;
  double m = 0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size() - 1);
}

// The convergence figures of the diagnosed atoms over the chains so far.
struct Figures {
  std::vector<AtomDiagnostics> atoms;
  double rhat = std::numeric_limits<double>::quiet_NaN();
  double min_ess = std::numeric_limits<double>::quiet_NaN();
  double max_se = std::numeric_limits<double>::quiet_NaN();
  bool converged = true;
  /// The automatic stop: every criterion that can be computed holds (with one chain, R-hat
  /// cannot, so one chain stops on ESS and standard error but is never `converged`).
  bool can_stop = true;
};

Figures diagnose(const std::vector<ChainRecord>& records, std::span<const std::uint32_t> diag_pos,
                 std::span<const std::uint32_t> diag_atoms, const SamplerOptions& options) {
  Figures fig;
  const std::size_t nd = diag_pos.size();
  const auto nchains = static_cast<std::uint32_t>(records.size());
  std::uint64_t nmin = records[0].kept, total_kept = 0;
  for (const ChainRecord& rec : records) {
    nmin = std::min(nmin, rec.kept);
    total_kept += rec.kept;
  }
  if (nd == 0) return fig;
  if (total_kept < 2) {
    fig.converged = fig.can_stop = false;
    return fig;
  }
  const bool with_rhat = nchains >= 2 && nmin >= 2;
  const auto total = static_cast<double>(total_kept);
  std::vector<double> means(nchains);
  double worst_rhat = 1.0, min_ess = std::numeric_limits<double>::infinity(), max_se = 0;
  fig.atoms.resize(nd);
  for (std::size_t j = 0; j < nd; ++j) {
    const std::uint32_t p = diag_pos[j];
    AtomDiagnostics& d = fig.atoms[j];
    d.atom = diag_atoms[j];
    // Gelman-Rubin R-hat with n the shortest chain.
    double w = 0;
    std::uint32_t with_samples = 0;
    for (std::uint32_t k = 0; k < nchains; ++k) {
      const ChainRecord& rec = records[k];
      if (rec.kept == 0) continue;
      means[with_samples++] = rec.mean(p);
      if (rec.kept >= 2) w += rec.var(p);
    }
    w /= nchains;
    const double b_over_n = variance(std::span<const double>(means.data(), with_samples));
    if (with_rhat) {
      const auto n = static_cast<double>(nmin);
      // R-hat is scale-free: a marginal of 0.99999989 in one chain and 0.99999988 in the other
      // (smk2000) would make it large though the chains agree to 1e-8. Atoms whose values vary
      // by less than 1e-6 (within and between chains) are left out.
      constexpr double kNegligible = 1e-12;
      if (w + b_over_n < kNegligible) {
        d.rhat = 1.0;
      } else if (w > 0) {
        d.rhat = std::sqrt(((n - 1) / n * w + b_over_n) / w);
      } else {
        d.rhat = std::numeric_limits<double>::infinity();  // constant chains that disagree
      }
      worst_rhat = std::max(worst_rhat, d.rhat);
    }
    // Effective sample size by batch means, summed over chains; the standard error of the pooled
    // mean, sqrt(sum_k n_k^2 se_k^2) / N, or the spread of the chain means if that is larger.
    double ess = 0, pooled_var = 0;
    bool varies = false;
    for (const ChainRecord& rec : records) {
      if (rec.kept < 2) continue;
      const auto nk = static_cast<double>(rec.kept);
      const double s2 = rec.var(p);
      if (s2 <= 1e-300) {
        ess += nk;
        continue;
      }
      varies = true;
      if (rec.full < 2) {
        ess += nk;
        pooled_var += nk * s2;  // no batches yet: as if independent
        continue;
      }
      const double vb = rec.batch_variance(j, nd);
      const double ess_k =
          vb <= 1e-300 ? nk : std::min(nk, nk * s2 / (static_cast<double>(rec.batch_size) * vb));
      ess += ess_k;
      pooled_var += nk * nk * s2 / ess_k;
    }
    const double within_se = std::sqrt(pooled_var) / total;
    const double between_se = with_samples >= 2 ? std::sqrt(b_over_n / with_samples) : 0.0;
    const double se = std::max(within_se, between_se);
    // When the spread of the chain means sets the standard error (constant chains that
    // disagree, stuck chains), it sets the sample size too, ESS = variance / se^2: a stuck atom
    // shows an ESS near the number of chains, not of samples.
    if (between_se > within_se && b_over_n > 1e-12) {
      double mean_all = 0, spread = 0;
      for (const ChainRecord& rec : records) {
        if (rec.kept > 0) mean_all += static_cast<double>(rec.kept) * rec.mean(p);
      }
      mean_all /= total;
      for (const ChainRecord& rec : records) {
        if (rec.kept == 0) continue;
        const double off = rec.mean(p) - mean_all;
        spread += static_cast<double>(rec.kept) * ((rec.kept >= 2 ? rec.var(p) : 0.0) + off * off);
      }
      ess = std::min(ess, spread / total / (se * se));
      varies = true;
    }
    d.ess = ess;
    d.std_error = se;
    if (varies) min_ess = std::min(min_ess, ess);
    max_se = std::max(max_se, se);
    const bool precise = ess >= options.min_ess && se <= options.target_error + 1e-12;
    const bool mixed = with_rhat && d.rhat < options.max_rhat;
    d.ok = precise && mixed;
    fig.converged = fig.converged && d.ok;
    fig.can_stop = fig.can_stop && precise && (mixed || nchains < 2);
  }
  if (with_rhat) fig.rhat = worst_rhat;
  if (!std::isinf(min_ess)) fig.min_ess = min_ess;
  fig.max_se = max_se;
  return fig;
}

}  // namespace

SamplingOutcome run_chains(const SamplerOptions& options, std::size_t num_atoms,
                           std::span<const std::uint32_t> tracked,
                           std::span<const std::uint32_t> diagnosed, const ChainFactory& factory) {
  const auto t0 = Clock::now();
  const std::uint32_t nchains = options.chains;
  const std::uint32_t cores = std::max(1u, std::thread::hardware_concurrency());
  const std::uint32_t nthreads =
      std::max(1u, std::min(options.threads == 0 ? cores : options.threads, nchains));
  const bool automatic = options.samples == 0;
  const std::uint64_t max_kept = automatic ? options.max_samples : options.samples;
  const std::uint64_t min_kept = automatic ? options.min_samples : options.samples;
  const std::uint64_t burn_in = options.burn_in;

  // Positions of the diagnosed atoms among the tracked ones.
  std::vector<std::uint32_t> pos_of(num_atoms, kNone);
  for (std::size_t i = 0; i < tracked.size(); ++i)
    pos_of[tracked[i]] = static_cast<std::uint32_t>(i);
  std::vector<std::uint32_t> diag_pos, diag_atoms;
  for (std::uint32_t a : diagnosed) {
    if (pos_of[a] == kNone) continue;
    diag_pos.push_back(pos_of[a]);
    diag_atoms.push_back(a);
  }
  const std::size_t nd = diag_pos.size();

  std::vector<ChainRecord> records(nchains);
  std::atomic<bool> stop_time{false};
  // A burn-in that would eat more than kBurnInShare of the time bound ends there, so a bounded
  // run on a slow model still keeps samples (and says so) instead of ending without any.
  const double burn_in_seconds = options.max_seconds > 0 ? options.max_seconds * kBurnInShare : 0;
  std::atomic<bool> burn_in_cut{false};

  auto start_chain = [&](std::uint32_t k) {
    ChainRecord& rec = records[k];
    rec.shift.assign(tracked.size(), 0.0);
    rec.sum.assign(tracked.size(), 0.0);
    rec.sumsq.assign(tracked.size(), 0.0);
    rec.batch.assign(static_cast<std::size_t>(kMaxBatches) * nd, 0.0F);
    rec.diag_values.assign(nd, 0.0);
    rec.batch_size = std::max<std::uint64_t>(1, min_kept / kMaxBatches);
    try {
      rec.chain = factory(k, derive_seed(options.seed, k));
    } catch (...) {
      rec.error = std::current_exception();
    }
  };
  auto advance = [&](std::uint32_t k, std::uint64_t steps) {
    ChainRecord& rec = records[k];
    if (rec.error || rec.stopped) return;
    try {
      for (std::uint64_t i = 0; i < steps; ++i) {
        if (rec.kept >= max_kept) return;  // a cut burn-in keeps samples ahead of the schedule
        if ((options.cancel != nullptr && options.cancel->load()) || stop_time.load()) {
          rec.stopped = true;
          return;
        }
        if (options.max_seconds > 0 && seconds_since(t0) > options.max_seconds) {
          stop_time.store(true);
          rec.stopped = true;
          return;
        }
        rec.chain->step();
        if (++rec.steps <= burn_in && rec.kept == 0) {
          if (burn_in_seconds <= 0 || !(burn_in_cut.load() || seconds_since(t0) > burn_in_seconds))
            continue;
          burn_in_cut.store(true);
        }
        auto cur = rec.chain->current();
        if (rec.kept == 0) {
          for (std::size_t t = 0; t < tracked.size(); ++t) rec.shift[t] = cur[tracked[t]];
        }
        for (std::size_t t = 0; t < tracked.size(); ++t) {
          const double v = cur[tracked[t]] - rec.shift[t];
          rec.sum[t] += v;
          rec.sumsq[t] += v * v;
        }
        for (std::size_t j = 0; j < nd; ++j) {
          rec.diag_values[j] = cur[tracked[diag_pos[j]]] - rec.shift[diag_pos[j]];
        }
        rec.add_to_batch(rec.diag_values);
        ++rec.kept;
      }
    } catch (...) {
      rec.error = std::current_exception();
    }
  };

  // The schedule, run by the last thread to reach the barrier after every round: the chains
  // stop together at a check point where the criteria hold, at max_kept, or when one stopped.
  std::uint64_t steps_done = 0, round_steps = 0, round_size = 1;
  std::uint64_t next_check = min_kept;
  auto last_round = Clock::now(), last_progress = t0;
  auto schedule = [&]() noexcept {
    steps_done += round_steps;
    const std::uint64_t kept = steps_done > burn_in ? steps_done - burn_in : 0;
    bool stop = kept >= max_kept;
    for (const ChainRecord& rec : records) stop = stop || rec.stopped || rec.error != nullptr;
    const auto now = Clock::now();
    try {
      if (!stop && automatic && kept >= next_check) {
        stop = diagnose(records, diag_pos, diag_atoms, options).can_stop;
        next_check = std::min(max_kept, kept + std::max(kMinCheckStep, kept / 8));
      }
      if (options.progress &&
          std::chrono::duration<double>(now - last_progress).count() >= kProgressSeconds) {
        last_progress = now;
        SamplerProgress p;
        for (const ChainRecord& rec : records) p.samples += rec.kept;
        p.seconds = std::chrono::duration<double>(now - t0).count();
        if (kept >= 2) {
          const Figures fig = diagnose(records, diag_pos, diag_atoms, options);
          p.max_std_error = fig.max_se;
          p.rhat = fig.rhat;
        }
        options.progress(p);
      }
    } catch (...) {
      // Progress is advisory; a failing callback must not take the chains down.
    }
    // Rounds of about kRoundSeconds that never cross a check point (the check points, not the
    // rounds, decide the result, so timing-dependent round sizes keep it reproducible).
    if (round_steps > 0) {
      const double dt = std::chrono::duration<double>(now - last_round).count();
      const double scale = dt > 0 ? kRoundSeconds / dt : 4.0;
      round_size = std::clamp<std::uint64_t>(
          static_cast<std::uint64_t>(static_cast<double>(round_size) * std::min(4.0, scale)), 1,
          1u << 20);
    }
    last_round = now;
    const std::uint64_t goal = burn_in + (automatic ? next_check : max_kept);
    round_steps = stop || goal <= steps_done ? 0 : std::min(round_size, goal - steps_done);
  };

  std::barrier sync(static_cast<std::ptrdiff_t>(nthreads), schedule);
  auto worker = [&](std::uint32_t t) {
    for (std::uint32_t k = t; k < nchains; k += nthreads) start_chain(k);
    sync.arrive_and_wait();
    while (round_steps > 0) {
      const std::uint64_t steps = round_steps;
      for (std::uint32_t k = t; k < nchains; k += nthreads) advance(k, steps);
      sync.arrive_and_wait();
    }
  };
  if (nthreads == 1) {
    worker(0);
  } else {
    std::vector<std::thread> pool;
    for (std::uint32_t t = 0; t < nthreads; ++t) pool.emplace_back(worker, t);
    for (auto& th : pool) th.join();
  }
  for (const ChainRecord& rec : records) {
    if (rec.error) std::rethrow_exception(rec.error);
  }

  SamplingOutcome out;
  out.chains = nchains;
  out.mean.assign(num_atoms, 0.0);
  for (const ChainRecord& rec : records) {
    out.samples += rec.kept;
    out.stopped_early = out.stopped_early || rec.stopped;
  }
  out.at_max_samples = automatic && !out.stopped_early;
  for (const ChainRecord& rec : records) {
    out.at_max_samples = out.at_max_samples && rec.kept >= max_kept;
  }
  if (burn_in_cut.load()) {
    out.burn_in_cut = true;
    for (const ChainRecord& rec : records) {
      out.shortest_burn_in = std::min(out.shortest_burn_in, rec.steps - rec.kept);
    }
  }
  if (out.stopped_early) {
    out.cancelled = options.cancel != nullptr && options.cancel->load();
    out.stop_reason = out.cancelled ? "cancelled" : "time bound";
  }
  if (out.samples == 0) {
    throw InferenceError("sampling stopped (" + out.stop_reason +
                         ") before the first sample after burn-in was kept");
  }
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    double s = 0;
    for (const ChainRecord& rec : records) {
      if (rec.kept > 0) s += rec.sum[i] + static_cast<double>(rec.kept) * rec.shift[i];
    }
    out.mean[tracked[i]] = s / static_cast<double>(out.samples);
  }
  Figures fig = diagnose(records, diag_pos, diag_atoms, options);
  out.rhat = fig.rhat;
  out.min_ess = fig.min_ess;
  if (nd > 0) out.max_std_error = fig.max_se;
  out.converged = fig.converged;
  out.diagnostics = std::move(fig.atoms);
  out.seconds = seconds_since(t0);
  return out;
}

}  // namespace ksmc::engine::infer_detail
