#pragma once
// Which topics to record: shell-style globs (fnmatch) to include and to exclude.

#include <string>
#include <vector>

namespace agdds::recorder {

/// True when `topic` matches one of `include` (or `include` is empty) and none of `exclude`.
bool topic_selected(const std::string& topic, const std::vector<std::string>& include,
                    const std::vector<std::string>& exclude);

}  // namespace agdds::recorder
