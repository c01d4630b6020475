// Reader for LOMAP `Ts` transition systems in YAML (tags !Ts and !!set).
#pragma once

#include <string>

#include "catlas/environment.hpp"

namespace catlas {

/// Loads a LOMAP `Ts` YAML file: states from graph.nodes (labels from `prop`,
/// `coordinate` "(col, row)" as xy, `shape` polygon), edges from graph.edges
/// `[from, to, {weight: W}]`. States are ordered by their numeric suffix when
/// all ids are `<letters><number>`, else by name. Throws InputError with the
/// file, line and column of any problem.
Environment load_lomap(const std::string& path);

/// Same from YAML text; `file` names it in messages.
Environment parse_lomap(const std::string& text, const std::string& file);

}  // namespace catlas
