// lapsurgie-study's command line: a command, then options each with a value.

#include "study_arguments.hpp"

#include <set>

namespace lapsurgie::study_cli {

const char* const usage_text =
    "usage: lapsurgie-study import --db FILE --trials CSV [--tlx CSV] [--study NAME]\n"
    "       lapsurgie-study export --db FILE --trials CSV --tlx CSV [--study NAME]\n"
    "       lapsurgie-study report --db FILE --format json|markdown|csv [--study NAME]\n"
    "       lapsurgie-study --help\n"
    "\n"
    "import  adds the trials (and questionnaires) of CSV files to the study, creating\n"
    "        the database and the study as needed; a bad row refuses everything\n"
    "export  writes the study's trials and questionnaires in the order they were\n"
    "        recorded (importing them again elsewhere gives the same values exactly)\n"
    "report  the statistics of the official trials as the paper reports them, to stdout\n"
    "\n"
    "--study NAME  the study in the database (default peg-transfer)\n"
    "\n"
    "CSV columns (docs/study.md):\n"
    "  trials: participant,group,platform,trial,official,time_s,failed_pickup,\n"
    "          stretch_pegs,stretch_handoff,drop,collision,straw\n"
    "  tlx:    participant,platform,mental,physical,accuracy,feedback,overall\n"
    "\n"
    "Exit status: 0 done, 1 a refused file or database (stderr names the file, the\n"
    "line, the column and the rule), 2 usage.\n";

Expected<Arguments> parse_arguments(const std::vector<std::string>& args) {
  Arguments out;
  for (const auto& arg : args)
    if (arg == "--help" || arg == "-h") return out;
  if (args.empty()) return Error{"a command is needed: import, export or report"};
  const std::string& command = args[0];
  std::set<std::string> allowed{"--db", "--study"};
  if (command == "import") {
    out.command = Command::import;
    allowed.insert({"--trials", "--tlx"});
  } else if (command == "export") {
    out.command = Command::export_files;
    allowed.insert({"--trials", "--tlx"});
  } else if (command == "report") {
    out.command = Command::report;
    allowed.insert("--format");
  } else {
    return Error{"unknown command '" + command + "' (import, export or report)"};
  }
  std::set<std::string> given;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& option = args[i];
    if (allowed.count(option) == 0)
      return Error{"'" + option + "' is not an option of " + command};
    if (!given.insert(option).second) return Error{option + " given twice"};
    if (i + 1 >= args.size() || args[i + 1].empty())
      return Error{option + " needs a value"};
    const std::string& value = args[++i];
    if (option == "--db") out.db = value;
    else if (option == "--study") out.study = value;
    else if (option == "--trials") out.trials = value;
    else if (option == "--tlx") out.tlx = value;
    else out.format = value;
  }
  if (out.db.empty()) return Error{command + " needs --db FILE"};
  if (out.command != Command::report && !out.trials) return Error{command + " needs --trials CSV"};
  if (out.command == Command::export_files && !out.tlx) return Error{"export needs --tlx CSV"};
  if (out.command == Command::report) {
    if (!out.format) return Error{"report needs --format json|markdown|csv"};
    if (*out.format != "json" && *out.format != "markdown" && *out.format != "csv")
      return Error{"--format must be json, markdown or csv (got '" + *out.format + "')"};
  }
  return out;
}

}  // namespace lapsurgie::study_cli
