// How long `ksmc lsp` takes from a change to its diagnostics, and whether memory stays bounded.
//   bench_lsp [BIG.mln]
// 1. A generated 200-line model (10 types, 20 predicates, 169 weighted formulas): 200 edits (a
//    character typed, then deleted, alternately breaking and fixing the last formula); median and
//    slowest time from didChange to the publishDiagnostics it returns. Target: 20 ms.
// 2. With BIG.mln (e.g. corpus/probcog/meals/meals_any_for.mln, 2.4 MB): open, then one edit at
//    its end; time of each. Target: 1 s.
// 3. 10,000 edits of the 200-line model: resident memory after 100 and after 10,000 edits.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "lsp/server.hpp"

namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string model_200() {
  const auto n = [](int i) { return std::to_string(i % 10); };
  std::string m = "// generated: 10 types, 20 predicates, 169 formulas (200 lines)\n";
  for (int i = 0; i < 10; ++i)
    m += "t" + n(i) + " = {A" + n(i) + ", B" + n(i) + ", C" + n(i) + "}\n";
  for (int i = 0; i < 10; ++i) m += "p" + n(i) + "(t" + n(i) + ", t" + n(i + 1) + ")\n";
  for (int i = 0; i < 10; ++i) m += "q" + n(i) + "(t" + n(i) + ")\n";
  for (int i = 0; i < 169; ++i) {
    const int a = i % 10;
    m += std::to_string(0.1 * (i % 17)) + " p" + n(a) + "(x, y) ^ p" + n(a + 1) + "(y, z) => q" +
         n(a) + "(x) v q" + n(a + 2) + "(z)\n";
  }
  return m;
}

json notification(const std::string& method, json params) {
  return json{{"jsonrpc", "2.0"}, {"method", method}, {"params", std::move(params)}};
}

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

long rss_kb() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

/// One edit at (line, character): inserts `text` (empty `text`: deletes one character there).
json edit(const std::string& uri, int version, std::size_t line, std::size_t ch,
          const std::string& text) {
  json range{{"start", {{"line", line}, {"character", ch}}},
             {"end", {{"line", line}, {"character", text.empty() ? ch + 1 : ch}}}};
  return notification("textDocument/didChange",
                      {{"textDocument", {{"uri", uri}, {"version", version}}},
                       {"contentChanges", {{{"range", range}, {"text", text}}}}});
}

struct Session {
  ksmc::lsp::Server server;
  std::string uri;
  int version = 1;
  Session(const std::string& path, const std::string& text, double* open_ms)
      : uri("file://" + path) {
    server.handle(
        json{{"jsonrpc", "2.0"}, {"id", 1}, {"method", "initialize"}, {"params", json::object()}});
    const auto t = Clock::now();
    server.handle(notification("textDocument/didOpen",
                               {{"textDocument", {{"uri", uri}, {"version", 1}, {"text", text}}}}));
    if (open_ms != nullptr) *open_ms = ms_since(t);
  }
  /// Applies one edit; returns the time until the diagnostics came back.
  double change(std::size_t line, std::size_t ch, const std::string& text) {
    const auto t = Clock::now();
    auto out = server.handle(edit(uri, ++version, line, ch, text));
    const double ms = ms_since(t);
    if (out.empty()) std::fprintf(stderr, "no diagnostics after an edit\n");
    return ms;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const std::string small = model_200();
  // Line 199 (0-based) is the last formula; deleting its last ')' breaks it, typing it fixes it.
  std::vector<double> times;
  Session s("/tmp/bench_lsp_200.mln", small, nullptr);
  std::size_t last = 199;
  std::size_t end_col = small.size() - small.rfind('\n', small.size() - 2) - 2;
  for (int i = 0; i < 200; ++i) {
    times.push_back(i % 2 == 0 ? s.change(last, end_col - 1, "")
                               : s.change(last, end_col - 1, ")"));
  }
  std::sort(times.begin(), times.end());
  std::printf(
      "200-line model: %zu edits, diagnostics after a change: median %.2f ms, slowest %.2f ms\n",
      times.size(), times[times.size() / 2], times.back());

  if (argc > 1) {
    std::ifstream in(argv[1], std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string big = ss.str();
    if (big.empty()) {
      std::fprintf(stderr, "cannot read %s\n", argv[1]);
      return 2;
    }
    double open_ms = 0;
    Session b(argv[1], big, &open_ms);
    std::size_t lines = static_cast<std::size_t>(std::count(big.begin(), big.end(), '\n'));
    const double edit_ms = b.change(lines, 0, "// x");
    std::printf("%s (%zu bytes, %zu lines): open %.0f ms, diagnostics after an edit %.0f ms\n",
                argv[1], big.size(), lines, open_ms, edit_ms);
  }

  Session m("/tmp/bench_lsp_mem.mln", small, nullptr);
  long after_100 = 0;
  for (int i = 0; i < 10000; ++i) {
    if (i % 2 == 0) {
      m.change(last, end_col - 1, "");
    } else {
      m.change(last, end_col - 1, ")");
    }
    if (i == 99) after_100 = rss_kb();
  }
  std::printf("memory: %ld kB resident after 100 edits, %ld kB after 10,000\n", after_100,
              rss_kb());
  return 0;
}
