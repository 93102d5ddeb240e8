#include "lsp/transport.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace ksmc::lsp {
namespace {

TEST(Transport, ReadsFramedMessages) {
  std::istringstream in(frame("{\"a\":1}") + "Content-Type: x\r\ncontent-length: 2\r\n\r\n{}");
  ReadResult r = read_message(in);
  ASSERT_EQ(r.status, ReadResult::Status::Message);
  EXPECT_EQ(r.body, "{\"a\":1}");
  r = read_message(in);
  ASSERT_EQ(r.status, ReadResult::Status::Message);
  EXPECT_EQ(r.body, "{}");
  EXPECT_EQ(read_message(in).status, ReadResult::Status::EndOfInput);
}

TEST(Transport, BadHeadersAreSkipped) {
  std::istringstream in("Content-Length: x1\r\n\r\nNo colon here\r\n\r\n" + frame("{}"));
  EXPECT_EQ(read_message(in).status, ReadResult::Status::Bad);
  EXPECT_EQ(read_message(in).status, ReadResult::Status::Bad);
  EXPECT_EQ(read_message(in).status, ReadResult::Status::Message);
}

TEST(Transport, TruncatedBodyIsTheEnd) {
  std::istringstream in("Content-Length: 10\r\n\r\n{}");
  EXPECT_EQ(read_message(in).status, ReadResult::Status::EndOfInput);
}

TEST(Transport, TooLargeIsRefused) {
  std::istringstream in("Content-Length: 99999999999\r\n\r\n{}");
  EXPECT_NE(read_message(in).status, ReadResult::Status::Message);
}

}  // namespace
}  // namespace ksmc::lsp
