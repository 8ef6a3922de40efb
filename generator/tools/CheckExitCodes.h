// Process exit codes of the generator's checkers, arches-deposit-check and arches-cycle-check;
// kCheckExitCodesHelp is the --help footer that documents them (docs/generator.md lists them too).
#pragma once

namespace arches::generator::tools {

inline constexpr int kCheckPassed = 0;  // every configuration (or replayed turn) passed
inline constexpr int kCheckFailed = 1;  // at least one configuration failed, or a turn made an overlap
inline constexpr int kCheckUsage = 2;   // bad arguments, or an input or checkpoint that cannot be read

inline constexpr const char* kCheckExitCodesHelp =
    "Exit codes: 0 every check passed; 1 at least one check failed; 2 bad arguments, or an input or checkpoint "
    "that cannot be read.";

}  // namespace arches::generator::tools
