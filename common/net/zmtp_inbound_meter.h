// ZmtpInboundMeter: reads the ZMTP 3.x framing of the bytes one peer sends to a NULL-mechanism
// ZeroMQ socket and says when they pass a bound that libzmq does not enforce. libzmq hands a
// multipart message over only once its last frame has arrived and keeps every earlier frame
// until then, so frames marked MORE with no end grow the receiver without limit
// (ZMQ_MAXMSGSIZE bounds one frame, and the high-water mark counts whole messages only).
// The meter counts the frames and bytes of the unfinished message; ZmtpFrameGuard
// (zmtp_frame_guard.h) closes a connection whose meter objects.
//
// It never changes or holds the bytes: it only reads the greeting (64 bytes, ZMTP 3 or later)
// and then each frame's flags and size. Under CURVE a message's MORE flag is encrypted, so the
// meter serves NULL-mechanism sockets only (a CURVE socket admits no frame before ZAP does).
// Not thread-safe: one meter per connection, fed in order.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace dronerl {

struct ZmtpFrameLimits {
  // One frame, message or command (-1: no bound here; libzmq's ZMQ_MAXMSGSIZE still applies).
  int64_t max_frame_bytes = -1;
  // The frames marked MORE of the message not yet finished: their bytes and their count.
  // dronerl's own messages carry at most an empty delimiter and a routing frame before the last.
  uint64_t max_unfinished_bytes = 64 << 10;
  uint32_t max_unfinished_frames = 16;
};

class ZmtpInboundMeter {
 public:
  explicit ZmtpInboundMeter(const ZmtpFrameLimits& limits) : limits_(limits) {}

  // Reads the next `bytes` the peer sent. Returns "" while the stream is within the limits,
  // else why the connection must close (a greeting that is not ZMTP 3, a frame too big, an
  // unfinished message too big or of too many frames); after that it returns the same reason.
  std::string Feed(std::string_view bytes);

  uint64_t unfinished_bytes() const { return unfinished_bytes_; }

 private:
  enum class Stage { kGreeting, kFlags, kSize, kBody };
  std::string Fail(std::string reason);
  std::string FrameHeaderRead();  // checks the frame whose flags and size are now known

  ZmtpFrameLimits limits_;
  Stage stage_ = Stage::kGreeting;
  std::string failure_;
  uint8_t greeting_[11] = {};  // the signature and the major version are all it checks
  size_t greeting_read_ = 0;
  uint8_t flags_ = 0;
  uint64_t size_ = 0;
  int size_bytes_left_ = 0;
  uint64_t body_left_ = 0;
  uint64_t unfinished_bytes_ = 0;
  uint32_t unfinished_frames_ = 0;
};

}  // namespace dronerl
