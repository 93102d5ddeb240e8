#include "engine/infer/chains.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "engine/infer/rng.hpp"
#include "engine/infer/world_state.hpp"

namespace ksmc::engine::infer_detail {
namespace {

constexpr std::uint32_t kBatches = 20;  // batch means for the ESS

struct ChainRecord {
  std::vector<double> sum, sumsq;  // per tracked position
  std::vector<double> batch;       // kBatches x diagnosed
  std::uint64_t kept = 0;
  bool stopped = false;
  std::exception_ptr error;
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

}  // namespace

SamplingOutcome run_chains(const SamplerOptions& options, std::size_t num_atoms,
                           std::span<const std::uint32_t> tracked,
                           std::span<const std::uint32_t> diagnosed, const ChainFactory& factory) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const std::uint32_t nchains = options.chains;
  const std::uint32_t nthreads = std::max(1u, std::min(options.threads, nchains));
  const std::uint64_t steps_per_chain =
      static_cast<std::uint64_t>(options.burn_in) + options.samples;
  const std::uint32_t batch_size = std::max(1u, options.samples / kBatches);

  // Positions of the diagnosed atoms among the tracked ones.
  std::vector<std::uint32_t> pos_of(num_atoms, kNone);
  for (std::size_t i = 0; i < tracked.size(); ++i)
    pos_of[tracked[i]] = static_cast<std::uint32_t>(i);
  std::vector<std::uint32_t> diag_pos;
  for (std::uint32_t a : diagnosed) {
    if (pos_of[a] != kNone) diag_pos.push_back(pos_of[a]);
  }

  std::vector<ChainRecord> records(nchains);
  std::atomic<bool> stop_time{false};
  std::atomic<std::uint64_t> done{0};
  std::mutex progress_mutex;
  const std::uint64_t total_steps = steps_per_chain * nchains;
  const std::uint64_t progress_every = std::max<std::uint64_t>(1, total_steps / 200);

  auto run_one = [&](std::uint32_t k) {
    ChainRecord& rec = records[k];
    rec.sum.assign(tracked.size(), 0.0);
    rec.sumsq.assign(tracked.size(), 0.0);
    rec.batch.assign(static_cast<std::size_t>(kBatches) * diag_pos.size(), 0.0);
    try {
      std::unique_ptr<Chain> chain = factory(k, derive_seed(options.seed, k));
      for (std::uint64_t s = 0; s < steps_per_chain; ++s) {
        if ((options.cancel != nullptr && options.cancel->load()) || stop_time.load()) {
          rec.stopped = true;
          break;
        }
        if (options.max_seconds > 0 &&
            std::chrono::duration<double>(Clock::now() - t0).count() > options.max_seconds) {
          stop_time.store(true);
          rec.stopped = true;
          break;
        }
        chain->step();
        if (s >= options.burn_in) {
          auto cur = chain->current();
          for (std::size_t i = 0; i < tracked.size(); ++i) {
            double v = cur[tracked[i]];
            rec.sum[i] += v;
            rec.sumsq[i] += v * v;
          }
          std::uint64_t b = rec.kept / batch_size;
          if (b < kBatches) {
            double* row = rec.batch.data() + b * diag_pos.size();
            for (std::size_t j = 0; j < diag_pos.size(); ++j) row[j] += cur[tracked[diag_pos[j]]];
          }
          ++rec.kept;
        }
        std::uint64_t d = done.fetch_add(1) + 1;
        if (options.progress && d % progress_every == 0) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          options.progress(static_cast<double>(d) / static_cast<double>(total_steps));
        }
      }
    } catch (...) {
      rec.error = std::current_exception();
    }
  };

  if (nthreads == 1) {
    for (std::uint32_t k = 0; k < nchains; ++k) run_one(k);
  } else {
    std::atomic<std::uint32_t> next{0};
    std::vector<std::thread> pool;
    for (std::uint32_t t = 0; t < nthreads; ++t) {
      pool.emplace_back([&] {
        for (std::uint32_t k = next.fetch_add(1); k < nchains; k = next.fetch_add(1)) run_one(k);
      });
    }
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
  if (out.stopped_early) {
    out.stop_reason =
        (options.cancel != nullptr && options.cancel->load()) ? "cancelled" : "time bound";
  }
  if (out.samples == 0) {
    throw InferenceError("sampling stopped (" + out.stop_reason +
                         ") before the first sample after burn-in was kept");
  }
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    double s = 0;
    for (const ChainRecord& rec : records) s += rec.sum[i];
    out.mean[tracked[i]] = s / static_cast<double>(out.samples);
  }

  // Gelman-Rubin R-hat (max over diagnosed atoms), with n the shortest chain.
  std::uint64_t nmin = records[0].kept;
  for (const ChainRecord& rec : records) nmin = std::min(nmin, rec.kept);
  if (nchains >= 2 && nmin >= 2 && !diag_pos.empty()) {
    double worst = 1.0;
    const auto n = static_cast<double>(nmin);
    std::vector<double> means(nchains);
    for (std::uint32_t p : diag_pos) {
      double w = 0;
      for (std::uint32_t k = 0; k < nchains; ++k) {
        const ChainRecord& rec = records[k];
        const auto nk = static_cast<double>(rec.kept);
        means[k] = rec.sum[p] / nk;
        w += std::max(0.0, (rec.sumsq[p] - nk * means[k] * means[k]) / (nk - 1));
      }
      w /= nchains;
      double b_over_n = variance(means);
      double r = 1.0;
      if (w > 1e-300) {
        r = std::sqrt(((n - 1) / n * w + b_over_n) / w);
      } else if (b_over_n > 1e-24) {
        r = std::numeric_limits<double>::infinity();
      }
      worst = std::max(worst, r);
    }
    out.rhat = worst;
  }

  // Effective sample size by batch means, summed over chains, minimum over diagnosed atoms.
  double min_ess = std::numeric_limits<double>::infinity();
  std::vector<double> bm;
  for (std::size_t j = 0; j < diag_pos.size(); ++j) {
    const std::uint32_t p = diag_pos[j];
    double ess = 0;
    bool varies = false;
    for (const ChainRecord& rec : records) {
      const auto nk = static_cast<double>(rec.kept);
      std::uint64_t full = std::min<std::uint64_t>(kBatches, rec.kept / batch_size);
      if (rec.kept < 2) continue;
      double m = rec.sum[p] / nk;
      double s2 = std::max(0.0, (rec.sumsq[p] - nk * m * m) / (nk - 1));
      if (s2 <= 1e-300) {
        ess += nk;
        continue;
      }
      varies = true;
      if (full < 2) {
        ess += nk;
        continue;
      }
      bm.clear();
      for (std::uint64_t b = 0; b < full; ++b) {
        bm.push_back(rec.batch[b * diag_pos.size() + j] / batch_size);
      }
      double vb = variance(bm);
      ess += vb <= 1e-300 ? nk : std::min(nk, nk * s2 / (batch_size * vb));
    }
    if (varies) min_ess = std::min(min_ess, ess);
  }
  if (!std::isinf(min_ess)) out.min_ess = min_ess;
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace ksmc::engine::infer_detail
