// `dronerl report A.json B.json [--md OUT.md]`: the paper's Table 1 with the agents' evaluation
// reports side by side and the paper's own figures (Chronis et al. 2023) for reference.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/commands.h"

namespace dronerl {
namespace {

// One row of Table 1: how to read it from a report, and the paper's A* and A2C figures.
struct Row {
  const char* label;
  const char* key;
  const char* unit;  // printed after the value: "s" or "%" or ""
  double paper_astar;
  double paper_a2c;
};

constexpr Row kRows[] = {
    {"Flight duration (mean, completed routes)", "flight_time_mean_s", " s", 88.51, 17.00},
    {"Flight duration (stdev)", "flight_time_std_s", " s", 71.84, 5.22},
    {"Reach target", "reached_pct", " %", 98.2, 62.5},
    {"Crash on obstacle", "crash_obstacle_pct", " %", 1.8, 17.0},
    {"Crash on floor", "crash_floor_pct", " %", 0.0, 1.5},
    {"Crash on another drone (swarm)", "crash_drone_pct", " %", NAN, NAN},
    {"Failed to reach (timeout, out of bounds)", "failed_pct", " %", 0.0, 19.0},
    {"SPL (success weighted by path length)", "spl", "", NAN, NAN},
    {"Path length (mean)", "path_length_mean_m", " m", NAN, NAN},
    {"Evaluation wall time", "wall_s", " s", 25 * 3600.0, 5 * 3600.0},
};

std::string Format(double v, const char* unit) {
  if (std::isnan(v)) return "–";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(std::fabs(v) >= 1000 ? 0 : 2);
  out << v << unit;
  return out.str();
}

// Eval reports are JSON; JSON is YAML 1.2 flow syntax, so yaml-cpp reads it.
YAML::Node ReadReport(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open evaluation report");
  YAML::Node node;
  try {
    node = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": not a JSON evaluation report: " + e.what());
  }
  if (!node.IsMap() || !node["agent"] || !node["routes"])
    throw std::runtime_error(path + ": not an evaluation report (needs \"agent\" and \"routes\")");
  return node;
}

double Number(const YAML::Node& report, const char* key) {
  if (!report[key]) return NAN;
  try {
    return report[key].as<double>();
  } catch (const YAML::Exception&) {
    return NAN;
  }
}

}  // namespace

std::string RenderReportTable(const std::vector<std::string>& paths) {
  std::vector<YAML::Node> reports;
  reports.reserve(paths.size());
  for (const auto& p : paths) reports.push_back(ReadReport(p));
  std::ostringstream md;
  md << "| metric |";
  for (const auto& r : reports)
    md << " " << r["agent"].as<std::string>() << " (" << r["routes"].as<int>() << " routes) |";
  md << " paper A* | paper A2C |\n|---|";
  for (size_t i = 0; i < reports.size(); ++i) md << "---|";
  md << "---|---|\n";
  for (const Row& row : kRows) {
    md << "| " << row.label << " |";
    for (const auto& r : reports) md << " " << Format(Number(r, row.key), row.unit) << " |";
    md << " " << Format(row.paper_astar, row.unit) << " | " << Format(row.paper_a2c, row.unit)
       << " |\n";
  }
  return md.str();
}

void AddReportCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("report", "the paper's Table 1 from evaluation reports");
  auto paths = std::make_shared<std::vector<std::string>>();
  auto md_path = std::make_shared<std::string>();
  cmd->add_option("reports", *paths, "evaluation report JSON files (dronerl eval --json)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--md", *md_path, "also write the table to this Markdown file");
  cmd->callback([=] {
    const std::string table = RenderReportTable(*paths);
    std::cout << table;
    if (!md_path->empty()) {
      std::ofstream out(*md_path);
      out << table;
      if (!out) throw std::runtime_error(*md_path + ": cannot write");
    }
    *exit_code = 0;
  });
}

}  // namespace dronerl
