// CSV tables of results: one header line, one row per record, numbers that read back
// exactly (shortest round-trip form, so strtod of the text gives the same double).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace dhgen {

/// Shortest text that reads back to exactly `x` ("0.1", "1e-300", "-2.5"); -0 prints as "0".
/// Non-finite values have no CSV form: "nan", "inf" and "-inf" are printed, and callers that
/// promise finite output must check before.
std::string format_number(double x);

/// The same text written at `out`, which has room for format_number_room characters; returns
/// the end of the text. Allocates nothing (for writers of millions of numbers).
constexpr int format_number_room = 32;
char* format_number(double x, char* out);

/// A CSV table built row by row. Cells are numbers or short words (no quoting is needed:
/// a cell with a comma, quote or newline is an error).
class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> columns);

  const std::vector<std::string>& columns() const { return columns_; }
  /// Starts a row; then add() exactly columns().size() cells.
  CsvTable& row();
  CsvTable& add(double x);
  CsvTable& add(const std::string& word);
  CsvTable& add(bool flag);  // 1 or 0
  /// The whole table; throws std::logic_error when the last row is incomplete.
  std::string text() const;
  std::size_t rows() const { return rows_; }

 private:
  void separate();
  std::vector<std::string> columns_;
  std::string body_;
  std::size_t rows_ = 0, cells_in_row_ = 0;
};

/// Parses CSV text as written by CsvTable: the header and the rows of cells.
struct CsvData {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  /// Index of `column`; throws std::out_of_range naming it.
  std::size_t index(const std::string& column) const;
};
CsvData parse_csv(const std::string& text);

/// The finite double that all of `text` spells; nullopt for anything else (empty text,
/// trailing characters, inf, nan, or a value outside a double's range).
std::optional<double> parse_number(const std::string& text);

}  // namespace dhgen
