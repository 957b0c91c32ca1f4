// EscapeForLog: control bytes become escapes, so a peer's text stays inside its one log line.
#include "common/base/log_text.h"

#include <gtest/gtest.h>

#include <string>

namespace dronerl {
namespace {

TEST(EscapeForLogTest, ANewlineCannotStartALineOfItsOwn) {
  const std::string forged = "vm\n[2026-12-18 18:00:00.000] [info] worker 9 joined\r\x1b[2J";
  const std::string escaped = EscapeForLog(forged);
  EXPECT_EQ(escaped.find('\n'), std::string::npos);
  EXPECT_EQ(escaped.find('\r'), std::string::npos);
  EXPECT_EQ(escaped.find('\x1b'), std::string::npos);
  EXPECT_EQ(escaped, "vm\\n[2026-12-18 18:00:00.000] [info] worker 9 joined\\r\\x1b[2J");
}

TEST(EscapeForLogTest, PrintableTextAndUtf8PassAndBackslashesAreEscaped) {
  EXPECT_EQ(EscapeForLog("node-07.cluster, rack 3"), "node-07.cluster, rack 3");
  EXPECT_EQ(EscapeForLog("Zürich"), "Zürich");
  EXPECT_EQ(EscapeForLog("a\\nb\tc"), "a\\\\nb\\tc");
  EXPECT_EQ(EscapeForLog(std::string("nul\0x", 5)), "nul\\x00x");
}

TEST(EscapeForLogTest, LongTextIsCutAndSaysHowLongItWas) {
  EXPECT_EQ(EscapeForLog(std::string(1000, 'h'), 4), "hhhh...(1000 bytes)");
}

}  // namespace
}  // namespace dronerl
