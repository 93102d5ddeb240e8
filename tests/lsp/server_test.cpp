#include "lsp/server.hpp"

#include <gtest/gtest.h>

namespace ksmc::lsp {
namespace {

using json = nlohmann::json;

json request(int id, const std::string& method, json params) {
  return json{{"jsonrpc", "2.0"}, {"id", id}, {"method", method}, {"params", std::move(params)}};
}
json notification(const std::string& method, json params) {
  return json{{"jsonrpc", "2.0"}, {"method", method}, {"params", std::move(params)}};
}

TEST(Uri, RoundTripsPathsWithSpacesAndNonAscii) {
  EXPECT_EQ(uri_to_path("file:///a%20b/c%C3%BC.mln"), "/a b/cü.mln");
  EXPECT_EQ(path_to_uri("/a b/cü.mln"), "file:///a%20b/c%C3%BC.mln");
  EXPECT_EQ(uri_to_path(path_to_uri("/x/y+z.db")), "/x/y+z.db");
}

TEST(Server, PublishesDiagnosticsOnOpenAndClearsThemWhenFixed) {
  Server s;
  s.handle(request(1, "initialize", json::object()));
  auto out = s.handle(notification(
      "textDocument/didOpen",
      {{"textDocument", {{"uri", "file:///m.mln"}, {"version", 1}, {"text", "p(t)\n1 p(x\n"}}}}));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]["method"], "textDocument/publishDiagnostics");
  const json& d = out[0]["params"]["diagnostics"];
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0]["range"]["start"]["line"], 1);
  out = s.handle(notification(
      "textDocument/didChange",
      {{"textDocument", {{"uri", "file:///m.mln"}, {"version", 2}}},
       {"contentChanges",
        {{{"range",
           {{"start", {{"line", 1}, {"character", 5}}}, {"end", {{"line", 1}, {"character", 5}}}}},
          {"text", ")"}}}}}));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0]["params"]["diagnostics"].empty());
  EXPECT_EQ(out[0]["params"]["version"], 2);
}

TEST(Server, ExitCodeFollowsShutdown) {
  Server s;
  s.handle(request(1, "initialize", json::object()));
  s.handle(request(2, "shutdown", nullptr));
  s.handle(notification("exit", nullptr));
  EXPECT_TRUE(s.exited());
  EXPECT_EQ(s.exit_code(), 0);
  Server t;
  t.handle(notification("exit", nullptr));
  EXPECT_EQ(t.exit_code(), 1);
}

TEST(Server, GarbageGetsErrorsNotExceptions) {
  Server s;
  EXPECT_EQ(s.handle_text("{nope")[0]["error"]["code"], -32700);
  EXPECT_EQ(s.handle(request(1, "textDocument/hover", {}))[0]["error"]["code"], -32002);
  s.handle(request(2, "initialize", json::object()));
  EXPECT_EQ(s.handle(request(3, "textDocument/hover", {{"textDocument", 5}}))[0]["error"]["code"],
            -32602);
  EXPECT_EQ(s.handle(json::array())[0]["error"]["code"], -32600);
}

}  // namespace
}  // namespace ksmc::lsp
