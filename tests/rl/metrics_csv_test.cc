// MetricsCsv: every row is one line of the header's 11 fields, whatever the numbers: a mean
// return of 1e300 (its %.4f is 306 characters, and a 512-byte row buffer once cut the row's
// newline and last fields off), infinities and NaN.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "common/rl/training_progress.h"

namespace dronerl {
namespace {

namespace fs = std::filesystem;

TEST(MetricsCsvTest, EveryRowIsOneLineOfTheHeadersFieldsWhateverTheNumbers) {
  const fs::path path =
      fs::temp_directory_path() / ("dronerl-metrics-csv-" + std::to_string(getpid()) + ".csv");
  fs::remove(path);
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> returns = {
      12.5, 1e300, -1e300, inf, -inf, std::numeric_limits<double>::quiet_NaN(), 1e15, -3.25};
  {
    MetricsCsv csv(path);
    for (double r : returns) {
      MetricsRow row;
      row.env_steps = 1000;
      row.wall_s = 1e300;
      row.steps_per_sec = r;
      row.mean_return = r;
      row.success_rate = 0.5;
      row.stats.value_loss = r;
      row.eval_success_rate = 0.25;
      ASSERT_TRUE(csv.Append(row).ok());
    }
  }
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  ASSERT_EQ(header, MetricsCsv::kHeader);
  const auto fields = std::count(header.begin(), header.end(), ',');
  size_t rows = 0;
  for (std::string line; std::getline(in, line); ++rows) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), fields) << line;
    EXPECT_TRUE(line.ends_with(",0.2500")) << "the row's last field is gone: " << line;
    EXPECT_LT(line.size(), 200u) << line;
  }
  EXPECT_EQ(rows, returns.size());
  std::ifstream again(path);
  std::string text((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("1000,1e+300,12.5,12.5000,0.5000,"), std::string::npos) << text;
  fs::remove(path);
}

}  // namespace
}  // namespace dronerl
