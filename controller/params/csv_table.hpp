#pragma once
// A numeric CSV file with one header line, read whole into named columns. Used for the data maps in
// data/ and for drive cycles. Every error names the file, the line and the column.
#include <string>
#include <vector>

namespace eco::params {

class CsvTable {
 public:
  // Reads path; throws std::runtime_error if the file is missing or empty, if a row has a different
  // number of fields than the header, or if a field is not a finite number.
  static CsvTable read(const std::string& path);

  // The column named name; throws naming the file and the column if there is none.
  const std::vector<double>& column(const std::string& name) const;
  std::size_t rows() const { return rows_; }
  const std::string& path() const { return path_; }
  // 1-based line number in the file of data row i (the header is line 1), for error messages.
  std::size_t lineOfRow(std::size_t i) const { return line_of_row_[i]; }

 private:
  std::string path_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  std::vector<std::size_t> line_of_row_;
  std::size_t rows_ = 0;
};

}  // namespace eco::params
