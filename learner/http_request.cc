// ParseRequestHead and HttpResponse: RFC 9112's request line and header fields, strictly
// enough that garbage (TLS hello, binary) is a 400 rather than a guess.
#include "learner/http_request.h"

#include <algorithm>
#include <cctype>

namespace dronerl {
namespace {

std::string Lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool IsToken(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) ||
           std::string_view("!#$%&'*+-.^_`|~").find(static_cast<char>(c)) != std::string_view::npos;
  });
}

const char* Reason(int code) {
  switch (code) {
    case 200:
      return "OK";
    case 400:
      return "Bad Request";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 413:
      return "Content Too Large";
    case 503:
      return "Service Unavailable";
    default:
      return "Error";
  }
}

}  // namespace

HttpRequestHead ParseRequestHead(std::string_view head) {
  HttpRequestHead r;
  const size_t line_end = head.find("\r\n");
  const std::string_view line = head.substr(0, line_end);
  const size_t sp1 = line.find(' ');
  const size_t sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp2 == std::string_view::npos || line.find(' ', sp2 + 1) != std::string_view::npos) return r;
  const std::string_view method = line.substr(0, sp1);
  const std::string_view target = line.substr(sp1 + 1, sp2 - sp1 - 1);
  const std::string_view version = line.substr(sp2 + 1);
  if (!IsToken(method) || target.empty() || target.front() != '/') return r;
  if (version != "HTTP/1.1" && version != "HTTP/1.0") return r;
  r.method = std::string(method);
  const size_t question = target.find('?');
  r.path = std::string(target.substr(0, question));
  if (question != std::string_view::npos) r.query = std::string(target.substr(question + 1));
  r.keep_alive = version == "HTTP/1.1";
  std::string_view rest = line_end == std::string_view::npos ? "" : head.substr(line_end + 2);
  while (!rest.empty()) {
    const size_t end = rest.find("\r\n");
    const std::string_view field = rest.substr(0, end);
    rest = end == std::string_view::npos ? "" : rest.substr(end + 2);
    const size_t colon = field.find(':');
    if (colon == std::string_view::npos || !IsToken(field.substr(0, colon))) return r;
    const std::string name = Lower(field.substr(0, colon));
    const std::string value = Lower(Trim(field.substr(colon + 1)));
    if (name == "connection" && value.find("close") != std::string::npos) r.keep_alive = false;
    if (name == "connection" && value.find("keep-alive") != std::string::npos) r.keep_alive = true;
    if (name == "content-length" && value.find_first_not_of('0') != std::string::npos)
      r.has_body = true;
    if (name == "transfer-encoding") r.has_body = true;
  }
  r.ok = true;
  return r;
}

std::string HttpResponse(int code, const std::string& content_type, const std::string& body,
                         bool keep_alive, const std::string& extra_headers) {
  return "HTTP/1.1 " + std::to_string(code) + " " + Reason(code) +
         "\r\nContent-Type: " + content_type +
         "\r\nContent-Length: " + std::to_string(body.size()) +
         "\r\nConnection: " + (keep_alive ? "keep-alive" : "close") + "\r\n" + extra_headers +
         "\r\n" + body;
}

}  // namespace dronerl
