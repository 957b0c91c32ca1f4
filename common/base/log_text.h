// EscapeForLog: text a peer supplied (hello.host, an evaluation job's agent or route set, a
// worker's error for a task) as it may appear inside one log line. A newline in it would start
// a line the peer wrote itself (a forged "[info] worker 7 joined" or a fake error), and an
// escape byte would drive the reader's terminal, so control bytes are written as escapes and
// the text is cut to a bound. Printable bytes, UTF-8 included, pass unchanged.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace dronerl {

// `text` with '\\' as "\\\\", '\n' "\\n", '\r' "\\r", '\t' "\\t", any other byte below 0x20 and
// 0x7f as "\\xNN"; beyond `max_bytes` of input it is cut and ends with "...(N bytes)".
std::string EscapeForLog(std::string_view text, size_t max_bytes = 256);

}  // namespace dronerl
