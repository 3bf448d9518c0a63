#include "topic_filter.hpp"

#include <fnmatch.h>

namespace agdds::recorder {

bool topic_selected(const std::string& topic, const std::vector<std::string>& include,
                    const std::vector<std::string>& exclude) {
  auto any = [&](const std::vector<std::string>& globs) {
    for (const std::string& g : globs)
      if (fnmatch(g.c_str(), topic.c_str(), 0) == 0) return true;
    return false;
  };
  return (include.empty() || any(include)) && !any(exclude);
}

}  // namespace agdds::recorder
