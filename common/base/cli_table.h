// A program's command-line table: every subcommand path with its option names, as one JSON
// object, printed by the hidden flag `--print-cli-table` of dronerl, dronerl-learner and
// dronerl-worker. tests/docs/check_doc_commands.py reads it to check each command the README and
// docs/ show against the options the program really has (parsing a command with --help cannot
// do that: CLI11 stops parsing at --help).
//
// Output, keyed by the space-joined subcommand path ("" is the program itself):
//   {"program": "dronerl", "commands": {"": {"options": {"--help": false, ...},
//    "positionals": [], "subcommands": ["train", ...]}, "bench env": {...}, ...}}
// An option maps to whether it takes a value (true) or is a flag (false); each of its names
// (-h and --help) is listed.
//
// Templated on CLI11's App so that base keeps to the standard library: only the programs, which
// have CLI11, instantiate it.
#pragma once

#include <cstdlib>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dronerl {
namespace cli_table_internal {

// CLI11's option and subcommand names (and the space of a path) are made of these characters, so
// the JSON needs no escaping; a name outside them is refused rather than written unescaped.
inline const std::string& Checked(const std::string& name) {
  for (const char c : name) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '-' || c == '_' || c == '.' || c == '+' || c == ' ';
    if (!plain) throw std::invalid_argument("cli table: name needs escaping: " + name);
  }
  return name;
}

inline std::string Quoted(const std::string& name) {
  return "\"" + Checked(name) + "\"";
}

// Appends `"path": {...}` for app and then for each of its subcommands, depth first.
template <class App>
void AppendCommand(const App& app, const std::string& path, std::string* out) {
  std::string options, positionals;
  for (const auto* option : app.get_options()) {
    const bool takes_value = option->get_items_expected_max() > 0;
    if (option->get_positional()) {
      positionals += (positionals.empty() ? "" : ", ") + Quoted(option->get_single_name());
      if (!option->nonpositional()) continue;
    }
    for (const std::string& s : option->get_snames())
      options +=
          (options.empty() ? "" : ", ") + Quoted("-" + s) + ": " + (takes_value ? "true" : "false");
    for (const std::string& l : option->get_lnames())
      options += (options.empty() ? "" : ", ") + Quoted("--" + l) + ": " +
                 (takes_value ? "true" : "false");
  }
  // Named subcommands only: CLI11's option groups are unnamed subcommands, unused here.
  std::vector<const App*> children;
  for (const App* child : app.get_subcommands(std::function<bool(const App*)>{}))
    if (!child->get_name().empty()) children.push_back(child);
  std::string names;
  for (const App* child : children)
    names += (names.empty() ? "" : ", ") + Quoted(child->get_name());
  *out += (out->empty() ? "" : ",\n  ") + Quoted(path) + ": {\"options\": {" + options +
          "}, \"positionals\": [" + positionals + "], \"subcommands\": [" + names + "]}";
  for (const App* child : children)
    AppendCommand(*child, path.empty() ? child->get_name() : path + " " + child->get_name(), out);
}

}  // namespace cli_table_internal

// The table of app (the whole program, from its root App) as JSON.
template <class App>
std::string CliTableJson(const App& app) {
  std::string commands;
  cli_table_internal::AppendCommand(app, "", &commands);
  const std::string& invoked = app.get_name();  // argv[0], e.g. build/bin/dronerl
  const std::string program = invoked.substr(invoked.find_last_of('/') + 1);
  return "{\"program\": " + cli_table_internal::Quoted(program) + ",\n \"commands\": {\n  " +
         commands + "}}\n";
}

// Adds the hidden flag --print-cli-table to app (the root App, after every subcommand and
// option is registered, so the table is complete whenever the flag is parsed). It prints the
// table and ends the program with 0 before any required option or subcommand is checked: CLI11
// runs option callbacks before it checks requirements, and nothing has started yet to shut down.
template <class App>
void AddCliTableFlag(App& app) {
  app.add_flag_callback(
         "--print-cli-table",
         [&app] {
           std::cout << CliTableJson(app) << std::flush;
           std::exit(0);
         },
         "print every subcommand and option as JSON (for the docs' command check)")
      ->group("");  // the empty group hides it from --help
}

}  // namespace dronerl
