#include "common/plan/movingai.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dronerl {
namespace {

[[noreturn]] void Fail(const std::string& source, int line, const std::string& problem) {
  throw MovingAiFormatError(source + ":" + std::to_string(line) + ": " + problem);
}

// Reads "key N" with N > 0.
int ReadHeaderInt(std::istream& in, const std::string& source, int& line, const char* key) {
  std::string text;
  ++line;
  if (!std::getline(in, text)) Fail(source, line, std::string("missing '") + key + " N' line");
  std::istringstream fields(text);
  std::string word;
  int value = 0;
  std::string rest;
  if (!(fields >> word) || word != key || !(fields >> value) || (fields >> rest) || value <= 0) {
    Fail(source, line, std::string("expected '") + key + " N' with N > 0, got '" + text + "'");
  }
  return value;
}

std::string Trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  return s;
}

std::ifstream Open(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MovingAiFormatError(path + ": cannot open file");
  return in;
}

}  // namespace

OccupancyGrid ParseMovingAiMap(std::istream& in, const std::string& source) {
  int line = 1;
  std::string text;
  if (!std::getline(in, text) || Trimmed(text).rfind("type ", 0) != 0) {
    Fail(source, line, "expected 'type octile' as the first line");
  }
  const int height = ReadHeaderInt(in, source, line, "height");
  const int width = ReadHeaderInt(in, source, line, "width");
  ++line;
  if (!std::getline(in, text) || Trimmed(text) != "map") Fail(source, line, "expected 'map'");
  // Every row is read and checked before the grid is made, so memory follows the input's
  // size, never a header's claim (a 49 x 49,888,888 header would otherwise ask for 2.4 GB).
  std::vector<std::string> rows;
  for (int y = 0; y < height; ++y) {
    ++line;
    if (!std::getline(in, text)) {
      Fail(source, line,
           "map ends after " + std::to_string(y) + " of " + std::to_string(height) + " rows");
    }
    text = Trimmed(text);
    if (static_cast<int>(text.size()) != width) {
      Fail(source, line,
           "row has " + std::to_string(text.size()) + " cells, width is " + std::to_string(width));
    }
    for (int x = 0; x < width; ++x) {
      if (std::string_view(".GS@OTW").find(text[x]) == std::string_view::npos) {
        Fail(source, line,
             std::string("unknown terrain '") + text[x] + "' at column " + std::to_string(x));
      }
    }
    rows.push_back(std::move(text));
  }
  OccupancyGrid grid(width, height, 1.0, {0.0, 0.0}, CellState::kFree);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (std::string_view("@OTW").find(rows[y][x]) != std::string_view::npos)
        grid.Set({x, y}, CellState::kBlocked);
    }
  }
  // Text after the last row is ignored: distributed files may end with a citation block.
  return grid;
}

OccupancyGrid LoadMovingAiMap(const std::string& path) {
  std::ifstream in = Open(path);
  return ParseMovingAiMap(in, path);
}

std::vector<MovingAiScenario> ParseMovingAiScenarios(std::istream& in, const std::string& source) {
  std::string text;
  int line = 1;
  if (!std::getline(in, text)) Fail(source, line, "empty file, expected 'version 1'");
  {
    std::istringstream header(text);
    std::string word;
    double version = 0.0;
    if (!(header >> word >> version) || word != "version" || version < 1.0) {
      Fail(source, line, "expected 'version 1' as the first line, got '" + Trimmed(text) + "'");
    }
  }
  std::vector<MovingAiScenario> scenarios;
  while (std::getline(in, text)) {
    ++line;
    if (Trimmed(text).empty()) continue;
    std::istringstream fields(text);
    MovingAiScenario s;
    std::string rest;
    if (!(fields >> s.bucket >> s.map_name >> s.map_width >> s.map_height >> s.start.x >>
          s.start.y >> s.goal.x >> s.goal.y >> s.optimal_length) ||
        (fields >> rest)) {
      Fail(source, line,
           "expected 'bucket map width height start_x start_y goal_x goal_y optimal_length'");
    }
    if (!std::isfinite(s.optimal_length) || s.optimal_length < 0.0) {
      Fail(source, line, "optimal length must be a finite number >= 0");
    }
    scenarios.push_back(s);
  }
  return scenarios;
}

std::vector<MovingAiScenario> LoadMovingAiScenarios(const std::string& path) {
  std::ifstream in = Open(path);
  return ParseMovingAiScenarios(in, path);
}

void ValidateScenarios(const std::vector<MovingAiScenario>& scenarios, const OccupancyGrid& map,
                       const std::string& source) {
  for (size_t i = 0; i < scenarios.size(); ++i) {
    const MovingAiScenario& s = scenarios[i];
    const std::string where = source + ": scenario " + std::to_string(i + 1) + ": ";
    if (s.map_width != map.width() || s.map_height != map.height()) {
      throw MovingAiFormatError(where + "map size " + std::to_string(s.map_width) + "x" +
                                std::to_string(s.map_height) + " differs from the map's " +
                                std::to_string(map.width()) + "x" + std::to_string(map.height()));
    }
    for (const auto& [name, c] : {std::pair{"start", s.start}, std::pair{"goal", s.goal}}) {
      if (!map.InBounds(c)) {
        throw MovingAiFormatError(where + name + " (" + std::to_string(c.x) + ", " +
                                  std::to_string(c.y) + ") is outside the map");
      }
      if (!map.Passable(c)) {
        throw MovingAiFormatError(where + name + " (" + std::to_string(c.x) + ", " +
                                  std::to_string(c.y) + ") is on a blocked cell");
      }
    }
  }
}

MovingAiCheck CheckMovingAiScenarios(const OccupancyGrid& map,
                                     const std::vector<MovingAiScenario>& scenarios,
                                     GridPlanner& planner) {
  MovingAiCheck check;
  planner.ResetStats();
  for (size_t i = 0; i < scenarios.size(); ++i) {
    const MovingAiScenario& s = scenarios[i];
    const PlanResult r = planner.Plan(map, s.start, s.goal);
    ++check.scenarios;
    if (r.found()) ++check.solved;
    const double tolerance = 1e-4 * std::max(1.0, s.optimal_length);
    if (!r.found() || std::abs(r.length_cells - s.optimal_length) > tolerance) {
      if (check.mismatches++ == 0) {
        std::ostringstream what;
        what.precision(10);
        what << "scenario " << i + 1 << " (" << s.start.x << "," << s.start.y << ")->(" << s.goal.x
             << "," << s.goal.y << "): expected " << s.optimal_length << ", "
             << (r.found() ? "found " + std::to_string(r.length_cells)
                           : std::string(PlanStatusName(r.status)));
        check.first_mismatch = what.str();
      }
    }
  }
  check.mean_ms = planner.stats().mean_ms();
  check.max_ms = planner.stats().max_ms;
  check.expansions_mean = planner.stats().expansions_mean();
  return check;
}

}  // namespace dronerl
