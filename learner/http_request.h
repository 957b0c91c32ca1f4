// The little of HTTP/1.1 the metrics endpoint speaks: a request head (request line and
// headers, up to the blank line) parsed into what the server decides on, and a response
// written out whole. No bodies are read: a request that announces one is refused (413).
#pragma once

#include <string>
#include <string_view>

namespace dronerl {

struct HttpRequestHead {
  bool ok = false;          // a request line and headers that parse
  std::string method;       // "GET", ...
  std::string path;         // the target without its query ("/metrics")
  std::string query;        // what follows '?' in the target, "" when none ("from=0")
  bool keep_alive = false;  // HTTP/1.1 without "Connection: close", or 1.0 with keep-alive
  bool has_body = false;    // a Content-Length above 0 or any Transfer-Encoding
};

// `head`: the bytes before the first CRLF CRLF.
HttpRequestHead ParseRequestHead(std::string_view head);

// "HTTP/1.1 <code> <reason>" with Content-Type, Content-Length and Connection, then `body`.
std::string HttpResponse(int code, const std::string& content_type, const std::string& body,
                         bool keep_alive, const std::string& extra_headers = "");

}  // namespace dronerl
