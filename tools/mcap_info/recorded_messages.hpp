#pragma once
// What the inspector's exports share about recorded messages: a channel's type name (the
// recorded bytes are read back with dds::from_cdr).

#include <string>

#include "agdds/mcap/reader.hpp"

namespace agdds::mcap_info {

/// The channel's `type_name` metadata (the recorder writes it), else its schema's name.
inline std::string recorded_type(const mcap::Reader& r, const mcap::Channel& ch) {
  if (auto it = ch.metadata.find("type_name"); it != ch.metadata.end() && !it->second.empty()) return it->second;
  auto s = r.schemas().find(ch.schema_id);
  return s != r.schemas().end() ? s->second.name : "";
}

}  // namespace agdds::mcap_info
