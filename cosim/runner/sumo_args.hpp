#pragma once
// SUMO's command line for a run, ecodrive's options and the user's (--sumo-arg) in one.
//
// SUMO refuses an option given twice on its command line ("A value for the option 'additional-files' was
// already set"), and a file-list option given there replaces the configuration file's value. So the runner
// never appends the user's arguments blindly:
//  - mergeSumoArgs: the later list's options replace the earlier list's options of the same name (in the
//    earlier one's place), so a --sumo-arg overrides ecodrive's own choice (--step-length, --seed, ...);
//  - file lists (additional-files, route-files) are not replaced but joined by the runner: the
//    configuration's own, ecodrive's, then the user's (takeFileList removes the user's from the list).
// No SUMO here: plain strings, checked by tests/unit without SUMO.
#include <string>
#include <vector>

namespace eco::cosim {

// One option of a SUMO command line: its long name without dashes ("step-length"; SUMO's one-letter
// abbreviations -c -n -r -a -b -e are spelled out) and its values (none for a bare switch such as
// "--no-warnings").
struct SumoOption {
  std::string name;
  std::vector<std::string> values;
};

// Parses command-line tokens: "--name value...", "--name=value", "-a value", a bare "--switch". A token
// that is not an option belongs to the option before it (a negative number is a value). Throws
// std::invalid_argument naming --sumo-arg and the token when a value comes before any option.
std::vector<SumoOption> parseSumoArgs(const std::vector<std::string>& tokens);

// The tokens of options, in order ("--name", values...).
std::vector<std::string> sumoTokens(const std::vector<SumoOption>& options);

// earlier's options, each replaced by later's option of the same name when there is one, followed by
// later's options that earlier lacks. Returns the tokens.
std::vector<std::string> mergeSumoArgs(const std::vector<std::string>& earlier, const std::vector<std::string>& later);

// Removes every `name` option from options and returns its values split at commas, in order (empty
// entries dropped, surrounding blanks trimmed).
std::vector<std::string> takeFileList(std::vector<SumoOption>* options, const std::string& name);

// The last value of option `name` in options; "" when absent.
std::string lastValue(const std::vector<SumoOption>& options, const std::string& name);

// Splits a SUMO file list ("a.xml, b.xml") at commas, trimming blanks and dropping empty entries.
std::vector<std::string> splitFileList(const std::string& list);

// Joins file names with commas (SUMO's list syntax); std::invalid_argument naming a file whose path has a comma.
std::string joinFileList(const std::vector<std::string>& files);

}  // namespace eco::cosim
