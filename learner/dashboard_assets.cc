// FindDashboardAsset: a linear look-up over the handful of embedded files.
#include "learner/dashboard_assets.h"

namespace dronerl {

const DashboardAsset* FindDashboardAsset(std::string_view path) {
  if (path == "/") path = "/index.html";
  size_t count = 0;
  const DashboardAsset* assets = EmbeddedDashboardAssets(&count);
  for (size_t i = 0; i < count; ++i)
    if (assets[i].path == path) return &assets[i];
  return nullptr;
}

const char* DashboardContentType(std::string_view path) {
  auto ends_with = [path](std::string_view suffix) {
    return path.size() >= suffix.size() && path.substr(path.size() - suffix.size()) == suffix;
  };
  if (ends_with(".js")) return "text/javascript; charset=utf-8";
  if (ends_with(".css")) return "text/css; charset=utf-8";
  if (ends_with(".html") || path == "/") return "text/html; charset=utf-8";
  return "application/octet-stream";
}

}  // namespace dronerl
