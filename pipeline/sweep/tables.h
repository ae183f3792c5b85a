// A sweep's results as a table: one Row per setting or baseline, the columns in a fixed order
// with their units in their names (_s seconds, _ms milliseconds, _bytes bytes, _db decibels),
// written as CSV (RFC 4180 quoting), Markdown and JSON.
#pragma once

#include <map>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

namespace trillium::sweep {

// Empty (not applicable), a number, a string or a flag.
using Cell = std::variant<std::monostate, double, std::string, bool>;

struct Row {
  std::map<std::string, Cell> cells;
  void set(const std::string& column, Cell v) { cells[column] = std::move(v); }
  // The number in a column, NaN when it is empty or not a number.
  double number(const std::string& column) const;
  std::string text(const std::string& column) const;  // "" when empty or not a string
  bool flag(const std::string& column) const;         // false when empty or not a flag
};

struct Column {
  std::string name;
  std::string description;  // with the unit
};

// Every column, in output order.
const std::vector<Column>& columns();

// A cell as text: numbers with up to 6 significant digits (integers exactly), flags as 1/0.
std::string cell_text(const Cell& c);

std::string to_csv(const std::vector<Row>& rows);
// The Markdown table (a readable subset of the columns) followed by `notes` (Markdown).
std::string to_markdown(const std::vector<Row>& rows, const std::string& title,
                        const std::string& notes);
nlohmann::json to_json(const std::vector<Row>& rows);

// CSV parsing for tests and for reading results back: header + rows of fields.
std::vector<std::vector<std::string>> parse_csv(const std::string& text);

}  // namespace trillium::sweep
