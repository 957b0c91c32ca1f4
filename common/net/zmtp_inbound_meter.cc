// ZmtpInboundMeter: the ZMTP 3.x framing read byte by byte (greeting, then flags, size, body).
#include "common/net/zmtp_inbound_meter.h"

#include <algorithm>

namespace dronerl {
namespace {

constexpr size_t kGreetingBytes = 64;
constexpr uint8_t kMore = 0x01;
constexpr uint8_t kLongSize = 0x02;
constexpr uint8_t kCommand = 0x04;

}  // namespace

std::string ZmtpInboundMeter::Fail(std::string reason) {
  failure_ = std::move(reason);
  return failure_;
}

std::string ZmtpInboundMeter::FrameHeaderRead() {
  if (limits_.max_frame_bytes >= 0 && size_ > static_cast<uint64_t>(limits_.max_frame_bytes))
    return Fail("a frame of " + std::to_string(size_) + " bytes (at most " +
                std::to_string(limits_.max_frame_bytes) + ")");
  if ((flags_ & kCommand) == 0 && (flags_ & kMore) != 0) {
    unfinished_bytes_ += size_;
    ++unfinished_frames_;
    if (unfinished_bytes_ > limits_.max_unfinished_bytes)
      return Fail("an unfinished message of " + std::to_string(unfinished_bytes_) +
                  " bytes in frames marked MORE (at most " +
                  std::to_string(limits_.max_unfinished_bytes) + ")");
    if (unfinished_frames_ > limits_.max_unfinished_frames)
      return Fail("an unfinished message of more than " +
                  std::to_string(limits_.max_unfinished_frames) + " frames");
  }
  return "";
}

std::string ZmtpInboundMeter::Feed(std::string_view bytes) {
  if (!failure_.empty()) return failure_;
  size_t i = 0;
  while (i < bytes.size()) {
    const auto byte = static_cast<uint8_t>(bytes[i]);
    switch (stage_) {
      case Stage::kGreeting: {
        if (greeting_read_ < sizeof(greeting_)) greeting_[greeting_read_] = byte;
        ++greeting_read_;
        ++i;
        // The signature is 0xFF, 8 bytes of padding, 0x7F (bit 0 set); then the major version.
        if (greeting_read_ == 1 && greeting_[0] != 0xFF) return Fail("not a ZMTP greeting");
        if (greeting_read_ == 10 && (greeting_[9] & 0x01) == 0) return Fail("not a ZMTP greeting");
        if (greeting_read_ == 11 && greeting_[10] < 3)
          return Fail("ZMTP " + std::to_string(greeting_[10]) + " (3 or later is spoken here)");
        if (greeting_read_ == kGreetingBytes) stage_ = Stage::kFlags;
        break;
      }
      case Stage::kFlags:
        flags_ = byte;
        size_ = 0;
        size_bytes_left_ = (flags_ & kLongSize) != 0 ? 8 : 1;
        stage_ = Stage::kSize;
        ++i;
        break;
      case Stage::kSize:
        size_ = (size_ << 8) | byte;
        ++i;
        if (--size_bytes_left_ == 0) {
          std::string failure = FrameHeaderRead();
          if (!failure.empty()) return failure;
          body_left_ = size_;
          stage_ = Stage::kBody;
        }
        break;
      case Stage::kBody: {
        const uint64_t take = std::min<uint64_t>(body_left_, bytes.size() - i);
        body_left_ -= take;
        i += take;
        break;
      }
    }
    if (stage_ == Stage::kBody && body_left_ == 0) {
      // A whole message frame without MORE ends the message: libzmq hands it over now.
      if ((flags_ & kCommand) == 0 && (flags_ & kMore) == 0) {
        unfinished_bytes_ = 0;
        unfinished_frames_ = 0;
      }
      stage_ = Stage::kFlags;
    }
  }
  return "";
}

}  // namespace dronerl
