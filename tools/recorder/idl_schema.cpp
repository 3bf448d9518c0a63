#include "idl_schema.hpp"

#include <regex>
#include <set>
#include <stdexcept>

namespace agdds::recorder {
namespace {

const IdlFile* find_file(const std::string& name) {
  for (const IdlFile& f : idl_files())
    if (name == f.name) return &f;
  return nullptr;
}

// Replaces each `#include "x.idl"` by x.idl's text (once per file; the include guards make a
// repeated inclusion harmless anyway).
std::string inline_includes(const IdlFile& file, std::set<std::string>& seen) {
  static const std::regex include_re(R"re(#include\s+"([^"]+)"[^\n]*)re");
  seen.insert(file.name);
  const std::string text = file.text;
  std::string out;
  auto last = text.cbegin();
  for (std::sregex_iterator it(text.begin(), text.end(), include_re), end; it != end; ++it) {
    out.append(last, text.cbegin() + it->position());
    last = text.cbegin() + it->position() + it->length();
    const std::string inc = (*it)[1];
    if (seen.count(inc)) continue;
    const IdlFile* f = find_file(inc);
    if (!f) throw std::runtime_error("recorder: " + std::string(file.name) + " includes unknown IDL file " + inc);
    out += "// ---- " + inc + " (included by " + file.name + ")\n" + inline_includes(*f, seen);
  }
  out.append(last, text.cend());
  return out;
}

}  // namespace

std::string idl_schema_for(const std::string& type_name) {
  const std::string simple = type_name.substr(type_name.rfind(':') == std::string::npos ? 0 : type_name.rfind(':') + 1);
  const std::regex def_re("\\b(struct|union|enum|bitmask)\\s+" + simple + "\\b");
  for (const IdlFile& f : idl_files()) {
    if (std::regex_search(f.text, def_re)) {
      std::set<std::string> seen;
      return inline_includes(f, seen);
    }
  }
  throw std::runtime_error("recorder: no IDL file defines " + type_name);
}

}  // namespace agdds::recorder
