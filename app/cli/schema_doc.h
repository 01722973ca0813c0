// The generated reference (docs/reference/*.md): `quadsim schema TOPIC` prints
// it, scripts/regenerate_reference.sh commits it, tests/app/reference_test.cc
// checks that the committed files are current.
//
// Each page is made from the declarations the program itself runs on: the
// config keys from the structs' visit() functions (walked on default-constructed
// structs, so types, defaults, ranges and names are those ConfigReader checks),
// the summary keys from app/scenarios/summary_schema.cc, the log channels from the
// scenarios' channel lists, the command line from its CLI11 definition.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace CLI {
class App;
}

namespace quadsim::app {

// The topics of `quadsim schema`, in the order its help lists them.
inline constexpr std::string_view kSchemaTopics[] = {"config", "summary", "log", "cli"};
// The script that rewrites the committed pages (named at the top of each).
inline constexpr std::string_view kReferenceScript = "scripts/regenerate_reference.sh";

// One configuration key as the reference prints it.
struct ConfigKeyDoc {
  std::string file;     // "scenario", "robot", "gait", "sweep"
  std::string section;  // its mapping's key path, "" at the top level ("locomotion.commands[]")
  std::string key;
  std::string type;           // "number", "3 numbers", "name", "mapping", ...
  std::string unit;           // from the key's suffix; "" when it has none
  std::string default_value;  // of a default-constructed struct
  std::string allowed;        // range or names; "" when anything of the type goes
  std::vector<std::string> names;  // a name field's allowed names
  std::string doc;                 // the one line of meaning beside its declaration
  bool is_section = false;         // a mapping or a list of mappings, with keys of its own
  std::string path() const { return section.empty() ? key : section + "." + key; }
};

// Every key of every configuration file, in declaration order (a section's
// keys after its own row).
std::vector<ConfigKeyDoc> config_keys();

// The unit a key's (or channel's) suffix says, "" for none: "_mps" m/s, "_Nm" N·m.
std::string unit_of(std::string_view key);

// A log channel name with its legs and joints written as <leg> and <joint>
// ("FR_hip_q_rad" -> "<leg>_<joint>_q_rad").
std::string channel_pattern(std::string_view channel);

// One group of log.csv channels: when they are there, and their patterns in column order.
struct LogGroup {
  std::string title;
  std::string when;
  std::vector<std::string> patterns;
};
std::vector<LogGroup> log_groups();
// The meaning of a channel pattern; "" when the reference has none.
std::string_view channel_meaning(std::string_view pattern);
// Every pattern that has a meaning (to find meanings no channel uses).
std::vector<std::string> documented_channel_patterns();

// The Markdown pages.
std::string config_reference();
std::string summary_reference();
std::string log_reference();
// From the command line's definition; captures option defaults without changing what --help prints.
std::string cli_reference(CLI::App& root);

}  // namespace quadsim::app
