// main() for every dronerl program: CLI11's set-up (the option tables) can throw before a
// program's own handlers run, so main catches whatever escapes, hands `report` one line of why
// and returns 1 (bugprone-exception-escape: nothing leaves main).
//   int main(int argc, char** argv) {
//     return GuardMain([&] { return Run(argc, argv); },
//                      [](const char* why) { spdlog::error("worker failed: {}", why); });
//   }
#pragma once

#include <exception>

namespace dronerl {

template <class Run, class Report>
int GuardMain(Run run, Report report) noexcept {
  try {
    return run();
  } catch (const std::exception& e) {
    report(e.what());
  } catch (...) {
    report("unknown error");
  }
  return 1;
}

}  // namespace dronerl
