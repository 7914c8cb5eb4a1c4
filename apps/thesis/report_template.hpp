// The thesis report's text (apps/thesis/report.template, embedded at build time) read into a
// report::Document, with the numbers, tables and lists the code computes put in its places.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "output/report.hpp"

namespace dhgen {

/// What fills the template's places (the syntax is in its header comment).
struct TemplateValues {
  std::map<std::string, std::string> text;                   // {{NAME}} inside text
  std::map<std::string, std::vector<report::Block>> blocks;  // {{NAME}} alone on a line
  /// !each NAME: one entry per item, each the values of the item's {{NAME}}s.
  std::map<std::string, std::vector<std::map<std::string, std::string>>> lists;
  bool figures = true;  // whether the !figure blocks are drawn
};

/// The document `text` describes, filled from `values`. Throws std::logic_error naming the
/// template's line for a place `values` does not fill or a line it cannot read.
report::Document fill_template(const std::string& text, const TemplateValues& values);

/// The text of the template's `!phrase NAME` block with its {{NAME}}s filled from `values`: a
/// sentence, or a part of one, that the code picks (as a list item's value) by what the
/// numbers say. Throws std::logic_error when there is no such phrase or a value is missing.
std::string template_phrase(const std::string& text, const std::string& name,
                            const std::map<std::string, std::string>& values = {});

/// The embedded apps/thesis/report.template.
const char* thesis_report_template();

}  // namespace dhgen
