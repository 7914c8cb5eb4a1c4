#include "thesis/report_template.hpp"

#include <sstream>
#include <stdexcept>

namespace dhgen {

namespace {

using report::Block;

/// A block of the template: its first line's number and its lines.
struct Lines {
  int line = 0;
  std::vector<std::string> text;
};

/// The template's blocks: runs of lines between blank lines, comments dropped.
std::vector<Lines> blocks_of(const std::string& text) {
  std::vector<Lines> out;
  std::istringstream in(text);
  std::string line;
  bool open = false;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.rfind("# ", 0) == 0 || line == "#") continue;
    if (line.empty()) {
      open = false;
      continue;
    }
    if (!open) out.push_back({number, {}});
    out.back().text.push_back(line);
    open = true;
  }
  return out;
}

[[noreturn]] void fail(int line, const std::string& why) {
  throw std::logic_error("apps/thesis/report.template:" + std::to_string(line) + ": " + why);
}

/// `text` with each {{NAME}} replaced by values.at(NAME).
std::string substitute(const std::string& text, const std::map<std::string, std::string>& values,
                       int line) {
  std::string out;
  std::size_t at = 0;
  for (std::size_t open; (open = text.find("{{", at)) != std::string::npos;) {
    const std::size_t close = text.find("}}", open);
    if (close == std::string::npos) fail(line, "'{{' without '}}'");
    const std::string name = text.substr(open + 2, close - open - 2);
    const auto it = values.find(name);
    if (it == values.end()) fail(line, "no value for {{" + name + "}}");
    out += text.substr(at, open - at) + it->second;
    at = close + 2;
  }
  return out + text.substr(at);
}

/// Lines `first`.. joined by single spaces, continuation indents dropped.
std::string joined(const std::vector<std::string>& lines, std::size_t first = 0) {
  std::string out;
  for (std::size_t i = first; i < lines.size(); ++i) {
    const std::size_t start = lines[i].find_first_not_of(' ');
    out += (out.empty() ? "" : " ") + lines[i].substr(start);
  }
  return out;
}

/// A list block's items: each "- " line and the indented lines after it.
std::vector<std::string> items_of(const Lines& block) {
  std::vector<std::string> items;
  for (const std::string& line : block.text) {
    if (line.rfind("- ", 0) == 0)
      items.push_back(line.substr(2));
    else if (line.rfind("  ", 0) == 0 && !items.empty())
      items.back() += " " + line.substr(2);
    else
      fail(block.line, "a list's line neither starts with '- ' nor is indented: " + line);
  }
  return items;
}

/// The blocks of one `!KIND ARGUMENT` block.
void add_directive(const Lines& block, const TemplateValues& values, std::vector<Block>& out) {
  const std::string& head = block.text.front();
  const std::size_t space = head.find(' ');
  const std::string kind = head.substr(1, space - 1);
  const std::string argument = space == std::string::npos ? "" : head.substr(space + 1);
  if (kind == "phrase") return;  // read by template_phrase, not shown
  if (kind == "each") {
    const auto entries = values.lists.find(argument);
    if (entries == values.lists.end()) fail(block.line, "no list '" + argument + "'");
    report::List list;
    for (const auto& entry : entries->second)
      list.items.push_back(substitute(joined(block.text, 1), entry, block.line));
    out.push_back(list);
    return;
  }
  const std::string body = substitute(joined(block.text, 1), values.text, block.line);
  if (kind == "note" || kind == "erratum") {
    out.push_back(report::Callout{
        kind == "note" ? report::Callout::Kind::note : report::Callout::Kind::erratum, argument,
        body});
  } else if (kind == "without-figures") {
    if (!values.figures)
      out.push_back(report::Callout{report::Callout::Kind::note, argument, body});
  } else if (kind == "figure") {
    if (values.figures)
      out.push_back(report::Figure{argument + ".png", body + " (also " + argument + ".svg)"});
  } else {
    fail(block.line, "unknown directive '!" + kind + "'");
  }
}

}  // namespace

report::Document fill_template(const std::string& text, const TemplateValues& values) {
  report::Document doc;
  for (const Lines& block : blocks_of(text)) {
    const std::string& head = block.text.front();
    if (head.rfind("= ", 0) == 0) {
      doc.title = substitute(joined(block.text).substr(2), values.text, block.line);
    } else if (head.rfind("### ", 0) == 0 || head.rfind("## ", 0) == 0) {
      const int level = head[2] == '#' ? 3 : 2;
      doc.blocks.push_back(report::Heading{
          level, substitute(joined(block.text).substr(level + 1), values.text, block.line)});
    } else if (head.rfind("- ", 0) == 0) {
      report::List list;
      for (const std::string& item : items_of(block))
        list.items.push_back(substitute(item, values.text, block.line));
      doc.blocks.push_back(list);
    } else if (head[0] == '!') {
      add_directive(block, values, doc.blocks);
    } else if (block.text.size() == 1 && head.rfind("{{", 0) == 0 &&
               head.find("}}") == head.size() - 2) {
      const auto it = values.blocks.find(head.substr(2, head.size() - 4));
      if (it == values.blocks.end()) fail(block.line, "no blocks for " + head);
      doc.blocks.insert(doc.blocks.end(), it->second.begin(), it->second.end());
    } else {
      doc.blocks.push_back(
          report::Paragraph{substitute(joined(block.text), values.text, block.line)});
    }
  }
  return doc;
}

std::string template_phrase(const std::string& text, const std::string& name,
                            const std::map<std::string, std::string>& values) {
  for (const Lines& block : blocks_of(text))
    if (block.text.front() == "!phrase " + name)
      return substitute(joined(block.text, 1), values, block.line);
  throw std::logic_error("apps/thesis/report.template: no !phrase " + name);
}

}  // namespace dhgen
