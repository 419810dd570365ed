#include "csv/csv_reader.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace csv {

namespace {

std::string located(const std::string& path, long line, const std::string& problem) {
  return line > 0 ? path + ":" + std::to_string(line) + ": " + problem : path + ": " + problem;
}

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}
bool is_line_end(char c) {
  return c == '\n' || c == '\r';
}

// A cursor over the text that counts lines (LF, CRLF and a lone CR each end one).
class Cursor {
 public:
  Cursor(std::string_view text, const std::string& path) : text_(text), path_(path) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // UTF-8 byte-order mark
  }
  bool done() const { return pos_ >= text_.size(); }
  char peek() const { return text_[pos_]; }
  long line() const { return line_; }
  void skip_blanks() {
    while (!done() && is_blank(peek())) ++pos_;
  }
  /// Consumes the field separator at the cursor, if there is one.
  bool separator() {
    if (done() || peek() != ',') return false;
    ++pos_;
    return true;
  }
  /// Consumes one line end at the cursor, if there is one.
  bool line_end() {
    if (done() || !is_line_end(peek())) return false;
    if (peek() == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n') ++pos_;
    ++pos_;
    ++line_;
    return true;
  }

  // One field, the cursor left on the separator, the line end or the end of the text.
  std::string field(std::size_t index, bool& quoted) {
    skip_blanks();
    quoted = !done() && peek() == '"';
    return quoted ? quoted_field_(index) : plain_field_(index);
  }

 private:
  std::string quoted_field_(std::size_t index) {
    const long opened = line_;
    ++pos_;
    std::string value;
    while (true) {
      if (done()) {
        throw ParseError(path_, opened,
                         "field " + std::to_string(index + 1) +
                             ": unterminated quoted field (its opening quote is never closed)");
      }
      const char c = peek();
      if (c == '"') {
        if (pos_ + 1 < text_.size() && text_[pos_ + 1] == '"') {
          value += '"';
          pos_ += 2;
          continue;
        }
        ++pos_;
        break;
      }
      if (is_line_end(c)) {
        line_end();
        value += '\n';
        continue;
      }
      value += c;
      ++pos_;
    }
    skip_blanks();
    if (!done() && peek() != ',' && !is_line_end(peek())) {
      throw ParseError(path_, line_,
                       "field " + std::to_string(index + 1) + ": unexpected '" +
                           std::string(1, peek()) +
                           "' after the closing quote (a quote inside a quoted field is "
                           "written twice: \"\")");
    }
    return value;
  }

  std::string plain_field_(std::size_t index) {
    const std::size_t start = pos_;
    while (!done() && peek() != ',' && !is_line_end(peek())) {
      if (peek() == '"') {
        throw ParseError(path_, line_,
                         "field " + std::to_string(index + 1) +
                             ": quote inside an unquoted field (quote the whole field and "
                             "write the quote twice: \"a \"\"b\"\"\")");
      }
      ++pos_;
    }
    std::size_t end = pos_;
    while (end > start && is_blank(text_[end - 1])) --end;
    return std::string(text_.substr(start, end - start));
  }

  std::string_view text_;
  const std::string& path_;
  std::size_t pos_ = 0;
  long line_ = 1;
};

}  // namespace

ParseError::ParseError(std::string path, long line, const std::string& problem)
    : std::runtime_error(located(path, line, problem)), path_(std::move(path)), line_(line) {}

int Table::column(std::string_view name) const {
  for (std::size_t k = 0; k < header.fields.size(); ++k) {
    if (header.fields[k] == name) return static_cast<int>(k);
  }
  return -1;
}

Table parse(std::string_view text, const std::string& path) {
  Table table;
  table.path = path;
  Cursor cursor(text, path);
  bool have_header = false;
  while (!cursor.done()) {
    Record record;
    record.line = cursor.line();
    bool any_quoted = false;
    do {
      bool quoted = false;
      record.fields.push_back(cursor.field(record.fields.size(), quoted));
      any_quoted = any_quoted || quoted;
    } while (cursor.separator());
    cursor.line_end();
    // A line of nothing but blanks is no record (a trailing empty line, a spacer).
    if (record.fields.size() == 1 && record.fields[0].empty() && !any_quoted) continue;
    if (!have_header) {
      const std::string& only = record.fields[0];
      // One unquoted field with semicolons or tabs: another separator, not one column.
      if (record.fields.size() == 1 && !any_quoted &&
          only.find_first_of(";\t") != std::string::npos) {
        throw ParseError(path, record.line,
                         "the header is one field '" + only +
                             "': fields must be separated by commas (not semicolons or tabs)");
      }
      table.header = std::move(record);
      have_header = true;
      continue;
    }
    if (record.fields.size() != table.header.fields.size()) {
      throw ParseError(path, record.line,
                       "the row has " + std::to_string(record.fields.size()) +
                           " fields, the header (line " + std::to_string(table.header.line) +
                           ") has " + std::to_string(table.header.fields.size()));
    }
    table.rows.push_back(std::move(record));
  }
  if (!have_header) throw ParseError(path, 0, "the file is empty (no header line)");
  return table;
}

Table read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ParseError(path, 0, std::string("cannot read: ") + std::strerror(errno));
  return parse(text.str(), path);
}

}  // namespace csv
