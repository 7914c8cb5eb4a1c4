#include "output/csv.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dhgen {

char* format_number(double x, char* out) {
  if (x == 0) {
    *out = '0';
    return out + 1;
  }
  // fmt prints the shortest round-trip representation (at most 24 characters).
  return fmt::format_to(out, FMT_COMPILE("{}"), x);
}

std::string format_number(double x) {
  char text[format_number_room];
  return std::string(text, format_number(x, text));
}

CsvTable::CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {
  for (std::size_t i = 0; i < columns_.size(); ++i) body_ += (i ? "," : "") + columns_[i];
  body_ += "\n";
}

CsvTable& CsvTable::row() {
  if (rows_ > 0 && cells_in_row_ != columns_.size())
    throw std::logic_error("CsvTable: row " + std::to_string(rows_) + " has " +
                           std::to_string(cells_in_row_) + " cells, expected " +
                           std::to_string(columns_.size()));
  if (rows_ > 0) body_ += "\n";
  ++rows_;
  cells_in_row_ = 0;
  return *this;
}

void CsvTable::separate() {
  if (rows_ == 0) throw std::logic_error("CsvTable: add() before row()");
  if (cells_in_row_ == columns_.size())
    throw std::logic_error("CsvTable: too many cells in row " + std::to_string(rows_));
  if (cells_in_row_++ > 0) body_ += ",";
}

CsvTable& CsvTable::add(double x) {
  separate();
  char text[format_number_room];
  body_.append(text, format_number(x, text));
  return *this;
}

CsvTable& CsvTable::add(const std::string& word) {
  if (word.find_first_of(",\"\n\r") != std::string::npos)
    throw std::logic_error("CsvTable: cell '" + word + "' needs quoting");
  separate();
  body_ += word;
  return *this;
}

CsvTable& CsvTable::add(bool flag) {
  separate();
  body_ += flag ? "1" : "0";
  return *this;
}

std::string CsvTable::text() const {
  if (rows_ > 0 && cells_in_row_ != columns_.size())
    throw std::logic_error("CsvTable: the last row is incomplete");
  return rows_ > 0 ? body_ + "\n" : body_;
}

std::size_t CsvData::index(const std::string& column) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == column) return i;
  throw std::out_of_range("no column '" + column + "'");
}

std::optional<double> parse_number(const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

CsvData parse_csv(const std::string& text) {
  CsvData data;
  std::istringstream lines(text);
  std::string line;
  const auto cells = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream ss(l + ",");
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    return out;
  };
  if (std::getline(lines, line)) data.columns = cells(line);
  while (std::getline(lines, line))
    if (!line.empty()) data.rows.push_back(cells(line));
  return data;
}

}  // namespace dhgen
