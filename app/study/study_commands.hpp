#pragma once
// lapsurgie-study's commands (docs/study.md, "lapsurgie-study"). Each returns
// the exit status: 0 done, 1 a refused file or database (said on stderr).

#include "study_arguments.hpp"

namespace lapsurgie::study_cli {

int run_import(const Arguments& args);
int run_export(const Arguments& args);
int run_report(const Arguments& args);

}  // namespace lapsurgie::study_cli
