// The YAML document of a model file: one document, no tags, no runaway aliases, plain and unique
// keys from a known set, lists of a known length (docs/design.md, Untrusted input).
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <sstream>

#include "loader.hpp"

namespace dhgen {
namespace loader {

std::string kind_of(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return "the scalar " + quote(node.Scalar());
    default: return "nothing";
  }
}

namespace {

/// Remembers the line of the last document start and ignores every other parser event.
struct DocumentStarts : YAML::EventHandler {
  int line = 1;
  void OnDocumentStart(const YAML::Mark& mark) override { line = mark.line + 1; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

/// The file's one YAML document. A second one is an error, as in PyYAML's safe_load,
/// rather than silently ignored. (YAML::LoadAll is not used: it never returns on some
/// inputs, such as a lone ",". The parser is asked for two documents at most.)
YAML::Node Loader::parse_yaml(const std::string& text) const {
  try {
    const YAML::Node root = YAML::Load(text);
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentStarts starts;
    if (parser.HandleNextDocument(starts) && parser.HandleNextDocument(starts))
      fail({{}, "", starts.line}, "a second YAML document; a model file holds exactly one");
    return root;
  } catch (const YAML::Exception& e) {
    // yaml-cpp's messages about tabs do not always say so, nor point at the tab's line.
    std::istringstream lines(text);
    std::string line;
    for (int number = 1; std::getline(lines, line); ++number)
      if (line.substr(0, line.find_first_not_of(" \t")).find('\t') != std::string::npos)
        fail({{}, "", number}, "a tab in the indentation; YAML indents with spaces only");
    fail({{}, "", e.mark.line >= 0 ? e.mark.line + 1 : 0}, "YAML syntax error: " + e.msg);
  }
}

/// Rejects every explicit tag (`!!python/object:...`, `!!str`, `!x`): a model file's values
/// are plain scalars, lists and mappings. Aliases are followed, within a budget of nodes,
/// so that nested aliases cannot make the walk exponential, and within a depth, so that an
/// alias inside its own anchor (`&a [*a]`, a cycle) cannot overflow the stack.
void Loader::check_tags(const Field& f) const {
  std::size_t budget = 100000;
  check_tags(f, budget, 0);
}

void Loader::check_tags(const Field& f, std::size_t& budget, int depth) const {
  if (budget-- == 0) fail(f, "the document's aliases expand to more than 100000 nodes");
  if (depth > 64)
    fail(f, "the document nests more than 64 levels deep (an alias inside its own anchor?)");
  const std::string& tag = f.node.Tag();
  if (!tag.empty() && tag != "?" && tag != "!")
    fail(f, "unsupported YAML tag " + quote(tag) + "; a model file uses no tags");
  if (f.node.IsSequence())
    for (std::size_t i = 0; i < f.node.size(); ++i)
      check_tags(
          {f.node[i], f.path + "[" + std::to_string(i + 1) + "]", line_of(f.node[i], f.line)},
          budget, depth + 1);
  if (f.node.IsMap())
    for (auto it = f.node.begin(); it != f.node.end(); ++it) {
      const int line = line_of(it->first, f.line);
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : "?";
      check_tags({it->first, f.path, line}, budget, depth + 1);
      check_tags({it->second, child_path(f.path, key), line}, budget, depth + 1);
    }
}

/// Reports keys that are not plain scalars, keys not in `allowed`, and repeated keys (YAML
/// readers disagree on which of two values wins), each as a problem of its own.
void Loader::check_keys(const Field& map, const std::vector<std::string>& allowed) {
  std::map<std::string, int> seen;
  for (auto it = map.node.begin(); it != map.node.end(); ++it) {
    const int line = line_of(it->first, map.line);
    if (!it->first.IsScalar()) {
      problem(line, map.path, "expected a plain key, got " + kind_of(it->first));
      continue;
    }
    const std::string key = it->first.Scalar();
    const std::string path = child_path(map.path, key);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      problem(line, path, "unknown key " + quote(key) + "; expected one of " + join(allowed));
    else if (!seen.emplace(key, line).second)
      problem(line, path,
              "duplicate key " + quote(key) + " (first given on line " + std::to_string(seen[key]) +
                  ")");
  }
}

/// The value of `key` in a mapping (the first, when check_keys has reported a repeat).
std::optional<Field> Loader::member(const Field& map, const std::string& key) const {
  for (auto it = map.node.begin(); it != map.node.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key)
      return Field{it->second, child_path(map.path, key), line_of(it->first, map.line)};
  return std::nullopt;
}

/// The value of `key`, or nothing after reporting that it is missing.
std::optional<Field> Loader::required(const Field& map, const std::string& key) {
  if (auto f = member(map, key)) return f;
  problem(map.line, child_path(map.path, key), "missing required key " + quote(key));
  return std::nullopt;
}

/// The items of a list of `min`..`max` items; `expected` describes the list in messages.
std::vector<Field> Loader::list(const Field& f, const std::string& expected, std::size_t min,
                                std::size_t max) const {
  if (!f.node.IsSequence()) fail(f, "expected " + expected + ", got " + kind_of(f.node));
  if (f.node.size() < min || f.node.size() > max)
    fail(f,
         "expected " + expected + ", got a list of " + std::to_string(f.node.size()) + " item(s)");
  std::vector<Field> items;
  for (std::size_t i = 0; i < f.node.size(); ++i)
    items.push_back(
        {f.node[i], f.path + "[" + std::to_string(i + 1) + "]", line_of(f.node[i], f.line)});
  return items;
}

}  // namespace loader
}  // namespace dhgen
