#pragma once
// The CSV reader of every CSV input of the project, for the dialects users produce: RFC 4180
// (fields in double quotes may hold commas, line breaks and doubled quotes), LF, CRLF or CR line
// ends, a UTF-8 byte-order mark, spaces and tabs around fields. Files as written by pandas
// (to_csv), R (write.csv: quoted header, row names under an empty column name) and spreadsheets
// ("CSV UTF-8": BOM and CRLF) read the same. Anything else is an error naming the file and the
// line: an unterminated quote, text after a closing quote, a quote inside an unquoted field, a
// row with another number of fields than the header.

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace csv {

/// A malformed file. what() is "<path>:<line>: <problem>"; line is 1-based (0: the file as a
/// whole, e.g. it cannot be opened).
class ParseError : public std::runtime_error {
 public:
  ParseError(std::string path, long line, const std::string& problem);
  const std::string& path() const { return path_; }
  long line() const { return line_; }

 private:
  std::string path_;
  long line_;
};

/// One record: its fields (quotes removed, unquoted fields trimmed of spaces and tabs) and the
/// line of the file it starts on.
struct Record {
  long line = 0;
  std::vector<std::string> fields;
};

/// A whole file: the header (first record) and the data records. Blank lines are skipped; every
/// data record has as many fields as the header.
struct Table {
  std::string path;
  Record header;
  std::vector<Record> rows;

  /// Index of the header field equal to `name`, or -1.
  int column(std::string_view name) const;
};

/// Parses CSV text; `path` names it in errors. Throws ParseError.
Table parse(std::string_view text, const std::string& path);

/// Reads and parses a file. Throws ParseError (also when it cannot be read or is empty).
Table read_file(const std::string& path);

}  // namespace csv
