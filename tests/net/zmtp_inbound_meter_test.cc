// ZmtpInboundMeter on hand-written ZMTP 3.0 streams: whole messages pass in any split, an
// unfinished message past its bytes or frames is refused, as are big frames and other greetings.
#include "common/net/zmtp_inbound_meter.h"

#include <gtest/gtest.h>

#include <string>

namespace dronerl {
namespace {

std::string Greeting(char major = 3) {
  std::string g(64, '\0');
  g[0] = static_cast<char>(0xFF);
  g[9] = 0x7F;
  g[10] = major;
  g.replace(12, 4, "NULL");
  return g;
}

std::string Frame(const std::string& body, bool more, bool command = false) {
  char flags = static_cast<char>((more ? 1 : 0) | (command ? 4 : 0));
  std::string out;
  if (body.size() > 255) {
    out += static_cast<char>(flags | 2);
    for (int shift = 56; shift >= 0; shift -= 8)
      out += static_cast<char>((body.size() >> shift) & 0xFF);
  } else {
    out += flags;
    out += static_cast<char>(body.size());
  }
  return out + body;
}

ZmtpFrameLimits Limits() {
  ZmtpFrameLimits limits;
  limits.max_frame_bytes = 4096;
  limits.max_unfinished_bytes = 10000;
  limits.max_unfinished_frames = 4;
  return limits;
}

TEST(ZmtpInboundMeterTest, WholeMessagesPassWhateverTheSplit) {
  std::string stream = Greeting() + Frame("\x05READY", false, true);
  for (int i = 0; i < 100; ++i) stream += Frame("", true) + Frame(std::string(3000, 'x'), false);
  ZmtpInboundMeter one_go(Limits());
  EXPECT_EQ(one_go.Feed(stream), "");
  ZmtpInboundMeter byte_by_byte(Limits());
  for (char c : stream) ASSERT_EQ(byte_by_byte.Feed(std::string(1, c)), "");
  EXPECT_EQ(byte_by_byte.unfinished_bytes(), 0u);
}

TEST(ZmtpInboundMeterTest, AnUnfinishedMessagePastItsBytesIsRefused) {
  ZmtpInboundMeter meter(Limits());
  ASSERT_EQ(meter.Feed(Greeting()), "");
  std::string failure;
  for (int i = 0; i < 4 && failure.empty(); ++i)
    failure = meter.Feed(Frame(std::string(4000, 'x'), true));
  EXPECT_NE(failure.find("unfinished message of 12000 bytes"), std::string::npos) << failure;
  EXPECT_EQ(meter.Feed(Frame("", false)), failure) << "a refusal is final";
}

TEST(ZmtpInboundMeterTest, AnUnfinishedMessageOfTooManyFramesIsRefused) {
  ZmtpInboundMeter meter(Limits());
  std::string failure = meter.Feed(Greeting());
  for (int i = 0; i < 5 && failure.empty(); ++i) failure = meter.Feed(Frame("", true));
  EXPECT_NE(failure.find("more than 4 frames"), std::string::npos) << failure;
}

TEST(ZmtpInboundMeterTest, TheLastFrameStartsTheCountAgain) {
  ZmtpInboundMeter meter(Limits());
  ASSERT_EQ(meter.Feed(Greeting()), "");
  for (int i = 0; i < 50; ++i)
    ASSERT_EQ(meter.Feed(Frame(std::string(4000, 'x'), true) + Frame("end", false)), "");
  EXPECT_EQ(meter.unfinished_bytes(), 0u);
}

TEST(ZmtpInboundMeterTest, ABigFrameOrCommandIsRefusedAtItsHeader) {
  ZmtpInboundMeter frame(Limits());
  const std::string big = Frame(std::string(5000, 'x'), false);
  EXPECT_NE(frame.Feed(Greeting() + big.substr(0, 9)).find("a frame of 5000 bytes"),
            std::string::npos);
  ZmtpInboundMeter command(Limits());
  EXPECT_NE(command.Feed(Greeting() + Frame(std::string(5000, 'x'), false, true)), "");
}

TEST(ZmtpInboundMeterTest, CommandsDoNotCountAsUnfinishedFrames) {
  ZmtpInboundMeter meter(Limits());
  ASSERT_EQ(meter.Feed(Greeting()), "");
  for (int i = 0; i < 100; ++i) ASSERT_EQ(meter.Feed(Frame("\x04PING", false, true)), "");
}

TEST(ZmtpInboundMeterTest, AGreetingThatIsNotZmtp3IsRefused) {
  EXPECT_NE(ZmtpInboundMeter(Limits()).Feed("GET / HTTP/1.1\r\n"), "");
  EXPECT_NE(ZmtpInboundMeter(Limits()).Feed(Greeting(2)).find("ZMTP 2"), std::string::npos);
  EXPECT_EQ(ZmtpInboundMeter(Limits()).Feed(Greeting(3)), "");
}

}  // namespace
}  // namespace dronerl
