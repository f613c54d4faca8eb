#pragma once
// A small strict CSV reader used only inside ptv::flow (load-cell series and
// runs tables). Kept here so flow does not depend on io.
//
// Format: the first non-blank, non-'#' line is the header; cells are separated
// by ',', trimmed of spaces/tabs/CR; lines that are blank or start with '#' are
// skipped; quotes are not supported. A row with a different number of cells
// than the header is an InputError naming the file and line.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ptv::flow::detail {

struct Csv {
  std::string where;                           ///< file name, for messages
  std::vector<std::string> columns;            ///< header cells
  std::vector<std::vector<std::string>> rows;  ///< data cells, each columns.size() long
  std::vector<std::size_t> lines;              ///< 1-based file line of each row

  /// Index of `name`, or nullopt.
  std::optional<std::size_t> find(const std::string& name) const;
  /// Index of `name`; InputError naming the file and listing the header otherwise.
  std::size_t require(const std::string& name) const;
  /// "file line N" for data row `row`.
  std::string at(std::size_t row) const;
};

Csv read_csv(const std::filesystem::path& path);
/// Same format from text (`where` names the source in messages).
Csv parse_csv(const std::string& text, const std::string& where);

enum class Cell { number, empty, nan, bad };
/// Parses a whole cell as a double. "nan"/"NaN" (any case) -> Cell::nan,
/// "" -> Cell::empty, trailing junk or inf -> Cell::bad. `out` set only on number.
Cell parse_number(const std::string& cell, double& out);

}  // namespace ptv::flow::detail
