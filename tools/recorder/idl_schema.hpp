#pragma once
// The "omgidl" schema of a message type: the text of the IDL file that defines it, with the files
// it includes inlined, so the schema stands alone in a recording.

#include <string>
#include <vector>

namespace agdds::recorder {

struct IdlFile {
  const char* name;  ///< e.g. "bench.idl"
  const char* text;
};

/// The project's IDL files (compiled in from idl/).
const std::vector<IdlFile>& idl_files();

/// The self-contained IDL text defining `type_name` ("agdds::msg::BenchSample"). Throws
/// std::runtime_error when no IDL file defines the type.
std::string idl_schema_for(const std::string& type_name);

}  // namespace agdds::recorder
