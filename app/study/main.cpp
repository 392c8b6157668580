// lapsurgie-study: the peg-transfer study's database from the command line,
// without Qt (docs/study.md, "lapsurgie-study").
//
//   lapsurgie-study import --db FILE --trials CSV [--tlx CSV] [--study NAME]
//   lapsurgie-study export --db FILE --trials CSV --tlx CSV [--study NAME]
//   lapsurgie-study report --db FILE --format json|markdown|csv [--study NAME]
//
// Exit status: 0 done, 1 a refused file or database, 2 usage.

#include <cstdio>
#include <string>
#include <vector>

#include "study_arguments.hpp"
#include "study_commands.hpp"

namespace cli = lapsurgie::study_cli;

int main(int argc, char** argv) {
  constexpr int exit_usage = 2;
  const std::vector<std::string> args(argv + 1, argv + argc);
  auto parsed = cli::parse_arguments(args);
  if (!parsed) {
    std::fprintf(stderr, "lapsurgie-study: %s\n", parsed.error().message.c_str());
    std::fputs(cli::usage_text, stderr);
    return exit_usage;
  }
  switch (parsed->command) {
    case cli::Command::help:
      std::fputs(cli::usage_text, stdout);
      return 0;
    case cli::Command::import:
      return cli::run_import(*parsed);
    case cli::Command::export_files:
      return cli::run_export(*parsed);
    case cli::Command::report:
      return cli::run_report(*parsed);
  }
  return exit_usage;
}
