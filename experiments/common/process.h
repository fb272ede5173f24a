#pragma once

// Child processes of the experiments: ablation runs (`vfa ablate`) and figure rendering
// (gnuplot, for PNGs).

#include <string>
#include <vector>

namespace vfa::experiments {

/// Runs argv (argv[0] an absolute path, or a name looked up on PATH) with stdout and stderr
/// into log_path; returns the exit status, -1 if it could not start or died on a signal.
int RunLogged(const std::vector<std::string>& argv, const std::string& log_path);

/// Renders `script` (a gnuplot script whose `set output` names `png_path + ".tmp"`) with the
/// gnuplot on PATH, then renames the result to png_path, so a PNG is either whole or absent.
/// Returns false with the reason in *message (gnuplot missing, its error, no output); the
/// script is kept as png_path with ".gp" for the record.
bool RenderPngWithGnuplot(const std::string& script, const std::string& png_path,
                          std::string* message);

}  // namespace vfa::experiments
