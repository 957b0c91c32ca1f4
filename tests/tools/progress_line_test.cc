// ProgressLine: the text (done/total, rate, ETA), a line every tenth into a file, one
// rewritten line on a terminal.
#include "tools/progress_line.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace dronerl {
namespace {

std::string Contents(std::FILE* f) {
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
  return s;
}

TEST(ProgressLine, Text) {
  EXPECT_EQ(ProgressLine::Text(250, 1000, "routes", 5.0),
            "250/1000 routes, 50.0 routes/s, ETA 15 s");
  EXPECT_EQ(ProgressLine::Text(0, 10, "routes", 0.0), "0/10 routes, ETA unknown");
  EXPECT_EQ(ProgressLine::Text(10, 10, "routes", 2.0), "10/10 routes, 5.0 routes/s, done in 2.0 s");
}

TEST(ProgressLine, ALineEveryTenthIntoAFile) {
  std::FILE* f = std::tmpfile();
  ProgressLine p("eval astar", "routes", 1000, f, /*terminal=*/false);
  for (int i = 1; i <= 1000; ++i) p.Update(i);
  p.Finish();
  const std::string s = Contents(f);
  int lines = 0;
  for (char c : s) lines += c == '\n';
  EXPECT_EQ(lines, 10) << s;  // 10%, ..., 90%, and the final line
  EXPECT_NE(s.find("eval astar: 100/1000 routes"), std::string::npos) << s;
  EXPECT_NE(s.find("eval astar: 1000/1000 routes"), std::string::npos) << s;
  EXPECT_EQ(s.find('\r'), std::string::npos);
  std::fclose(f);
}

TEST(ProgressLine, OneUpdatingLineOnATerminal) {
  std::FILE* f = std::tmpfile();
  ProgressLine p("eval policy", "routes", 50, f, /*terminal=*/true);
  for (int i = 1; i <= 50; ++i) p.Update(i);  // fast: only the first one is printed
  p.Finish();
  const std::string s = Contents(f);
  EXPECT_EQ(s.rfind("\r\033[K", 0), 0u) << s;
  int lines = 0;
  for (char c : s) lines += c == '\n';
  EXPECT_EQ(lines, 1) << s;
  EXPECT_NE(s.find("50/50 routes"), std::string::npos);
  std::fclose(f);
}

}  // namespace
}  // namespace dronerl
