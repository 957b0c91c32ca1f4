// The dashboard's routes on the metrics server over real loopback HTTP: GET / and its files
// (embedded, with a content security policy), /status.json (the status socket's JSON of the
// last snapshot), /metrics.csv in whole-line pieces from ?from=BYTE, /config.yaml, and the
// 404 and 400 answers; ReadRunFileChunk's cuts on its own.
#include <gtest/gtest.h>
#include <httplib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "learner/dashboard_assets.h"
#include "learner/metrics_server.h"
#include "learner/run_file_chunk.h"

namespace dronerl {
namespace {

std::filesystem::path ScratchDir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("dronerl-dashboard-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(RunFileChunk, ReturnsWholeLinesFromTheOffset) {
  const auto dir = ScratchDir("chunk");
  WriteFile(dir / "m.csv", "a,b\n1,2\n3,4\n5,");  // the last row is still being written
  RunFileChunk chunk;
  ASSERT_TRUE(ReadRunFileChunk((dir / "m.csv").string(), 0, 1 << 20, &chunk).ok());
  EXPECT_EQ(chunk.text, "a,b\n1,2\n3,4\n");
  EXPECT_EQ(chunk.next_offset, 12);
  EXPECT_EQ(chunk.file_size, 14);
  ASSERT_TRUE(ReadRunFileChunk((dir / "m.csv").string(), 4, 5, &chunk).ok());
  EXPECT_EQ(chunk.text, "1,2\n");  // 5 bytes allowed: cut back to the last whole line
  EXPECT_EQ(chunk.next_offset, 8);
  ASSERT_TRUE(ReadRunFileChunk((dir / "m.csv").string(), 12, 100, &chunk).ok());
  EXPECT_EQ(chunk.text, "");  // only the unfinished row: left for the next read
  EXPECT_EQ(chunk.next_offset, 12);
  ASSERT_TRUE(ReadRunFileChunk((dir / "m.csv").string(), 99, 100, &chunk).ok());
  EXPECT_EQ(chunk.next_offset, 14);
  WriteFile(dir / "long", std::string(10, 'x'));
  ASSERT_TRUE(ReadRunFileChunk((dir / "long").string(), 0, 4, &chunk).ok());
  EXPECT_EQ(chunk.text, "xxxx");  // a line longer than the limit still moves the reader on
  EXPECT_EQ(chunk.next_offset, 4);
  EXPECT_EQ(ReadRunFileChunk((dir / "none").string(), 0, 4, &chunk).code(),
            Status::Code::kNotFound);
  std::filesystem::create_symlink(dir / "m.csv", dir / "link.csv");
  EXPECT_EQ(ReadRunFileChunk((dir / "link.csv").string(), 0, 4, &chunk).code(),
            Status::Code::kIoError);  // O_NOFOLLOW: never through a link
  std::filesystem::remove_all(dir);
}

TEST(DashboardAssets, EmbedsThePageItsScriptsAndD3) {
  for (const char* path : {"/", "/index.html", "/dashboard.js", "/status_view.js",
                           "/metrics_feed.js", "/line_chart.js", "/dashboard.css", "/d3.min.js"}) {
    const DashboardAsset* asset = FindDashboardAsset(path);
    ASSERT_NE(asset, nullptr) << path;
    EXPECT_GT(asset->body.size(), 100u) << path;
  }
  EXPECT_EQ(FindDashboardAsset("/../CMakeLists.txt"), nullptr);
  EXPECT_EQ(FindDashboardAsset("/embed_assets.cmake"), nullptr);
  EXPECT_NE(FindDashboardAsset("/d3.min.js")->body.find("d3"), std::string_view::npos);
  EXPECT_STREQ(DashboardContentType("/dashboard.js"), "text/javascript; charset=utf-8");
  EXPECT_STREQ(DashboardContentType("/"), "text/html; charset=utf-8");
}

TEST(DashboardRoutes, ServeThePageStatusAndTheRunsFiles) {
  const auto dir = ScratchDir("routes");
  WriteFile(dir / "metrics.csv", "env_steps,wall_s\n10,1.0\n20,2.0\n");
  WriteFile(dir / "config.yaml", "train:\n  num_envs: 4\n");
  MetricsServer server("127.0.0.1", 0, dir.string());
  httplib::Client client("127.0.0.1", server.port());

  auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(page->get_header_value("Content-Security-Policy").find("script-src 'self'"),
            std::string::npos);
  EXPECT_NE(page->body.find("<script src=\"d3.min.js\">"), std::string::npos);

  wire::StatusReport report;
  report.set_state("training");
  report.set_env_steps(4096);
  report.add_workers()->set_host("<script>alert(1)</script>");
  server.Publish(report);
  auto status = client.Get("/status.json");
  ASSERT_TRUE(status);
  EXPECT_EQ(status->status, 200);
  EXPECT_EQ(status->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(status->get_header_value("Cache-Control"), "no-store");
  EXPECT_NE(status->body.find("\"state\":\"training\""), std::string::npos) << status->body;
  EXPECT_NE(status->body.find("\"env_steps\":4096"), std::string::npos);
  EXPECT_NE(status->body.find("\"host\":\"\\u003cscript\\u003ealert(1)\\u003c/script\\u003e\""),
            std::string::npos)
      << status->body;  // protobuf's JSON escapes < and >: even a careless reader gets no tag

  auto all = client.Get("/metrics.csv");
  ASSERT_TRUE(all);
  EXPECT_EQ(all->status, 200);
  EXPECT_EQ(all->body, "env_steps,wall_s\n10,1.0\n20,2.0\n");
  EXPECT_EQ(all->get_header_value("X-Next-Offset"), "31");
  std::ofstream(dir / "metrics.csv", std::ios::app) << "30,3.0\n";
  auto tail = client.Get("/metrics.csv?from=31");
  ASSERT_TRUE(tail);
  EXPECT_EQ(tail->body, "30,3.0\n");
  EXPECT_EQ(tail->get_header_value("X-Next-Offset"), "38");
  EXPECT_EQ(tail->get_header_value("X-File-Size"), "38");

  auto config = client.Get("/config.yaml");
  ASSERT_TRUE(config);
  EXPECT_EQ(config->body, "train:\n  num_envs: 4\n");

  auto bad_query = client.Get("/metrics.csv?from=-1");
  ASSERT_TRUE(bad_query);
  EXPECT_EQ(bad_query->status, 400);
  auto unknown = client.Get("/secret.txt");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  auto post = client.Post("/status.json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
  std::filesystem::remove(dir / "metrics.csv");
  auto gone = client.Get("/metrics.csv");
  ASSERT_TRUE(gone);
  EXPECT_EQ(gone->status, 404);  // no row written yet
  std::filesystem::remove_all(dir);
}

TEST(DashboardRoutes, WithoutARunDirectoryTheFilesAre404) {
  MetricsServer server("127.0.0.1", 0);
  httplib::Client client("127.0.0.1", server.port());
  auto csv = client.Get("/metrics.csv");
  ASSERT_TRUE(csv);
  EXPECT_EQ(csv->status, 404);
  auto metrics = client.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->status, 200);
}

}  // namespace
}  // namespace dronerl
