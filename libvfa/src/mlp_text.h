#pragma once

// The MLP's section of vfa's text model formats (private to libvfa), shared by Mlp::Save and
// the learned projection's file, which embeds one MLP.

#include <sstream>

#include "text_format.h"
#include "vfa/mlp.h"

namespace vfa::internal {

/// Appends the MLP's lines (structure, normalisation, one "layer" line per weight layer).
void AppendMlpBody(const Mlp& mlp, std::ostringstream* out);
/// Reads what AppendMlpBody wrote; fails through `reader` on any malformed or invalid entry.
Mlp ReadMlpBody(LineReader* reader);

}  // namespace vfa::internal
