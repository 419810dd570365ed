// The CSV reader on the files users bring: pandas' to_csv, R's write.csv and a spreadsheet's
// "CSV UTF-8" (files in data/, the pandas and R ones written by those tools) read to the same
// values; each malformed variant is refused with the file and the line of the fault.

#include "csv/csv_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

namespace csv {
namespace {

using testing::ElementsAre;
using testing::HasSubstr;
using testing::ThrowsMessage;

const std::string kData = CSV_TEST_DATA;

struct DialectCase {
  const char* file;
  std::vector<long> row_lines;  // where each data record starts
  bool has_label;               // a text column holding a comma and quotes
};

class CsvDialectTest : public testing::TestWithParam<DialectCase> {};

TEST_P(CsvDialectTest, ReadsThePointsAndTheQuotedLabel) {
  const DialectCase& c = GetParam();
  const Table table = read_file(kData + "/" + c.file);
  const int ratio = table.column("ratio");
  const int theta = table.column("theta");
  const int suction = table.column("suction");
  const int gap = table.column("gap");
  ASSERT_GE(ratio, 0);
  ASSERT_GE(theta, 0);
  ASSERT_GE(suction, 0);
  ASSERT_GE(gap, 0);
  ASSERT_EQ(table.rows.size(), 2u);
  const std::vector<std::vector<double>> expected{{1, 10, 1, 0.1}, {2, 20, 10, 0.05}};
  for (std::size_t r = 0; r < 2; ++r) {
    const Record& row = table.rows[r];
    EXPECT_EQ(row.line, c.row_lines[r]);
    EXPECT_EQ(std::stod(row.fields[ratio]), expected[r][0]);
    EXPECT_EQ(std::stod(row.fields[theta]), expected[r][1]);
    EXPECT_EQ(std::stod(row.fields[suction]), expected[r][2]);
    EXPECT_EQ(std::stod(row.fields[gap]), expected[r][3]);
  }
  if (c.has_label) {
    const int label = table.column("label");
    ASSERT_GE(label, 0);
    EXPECT_EQ(table.rows[0].fields[label], "dry, \"reference\"");
    EXPECT_EQ(table.rows[1].fields[label], "wet");
  }
}

INSTANTIATE_TEST_SUITE_P(Csv, CsvDialectTest,
                         testing::Values(DialectCase{"pandas.csv", {2, 3}, true},
                                         DialectCase{"pandas_index.csv", {2, 3}, true},
                                         DialectCase{"pandas_crlf.csv", {2, 3}, true},
                                         DialectCase{"r_write_csv.csv", {2, 3}, true},
                                         DialectCase{"r_write_csv_no_rownames.csv", {2, 3}, true},
                                         DialectCase{"spreadsheet_csv_utf8.csv", {2, 3}, true},
                                         DialectCase{"spaces.csv", {2, 4}, false}),
                         [](const testing::TestParamInfo<DialectCase>& param) {
                           std::string name = param.param.file;
                           name = name.substr(0, name.find('.'));
                           return name;
                         });

TEST(Csv, RWriteCsvRowNamesColumnHasAnEmptyName) {
  const Table table = read_file(kData + "/r_write_csv.csv");
  EXPECT_THAT(table.header.fields, ElementsAre("", "label", "ratio", "theta", "suction", "gap"));
  EXPECT_EQ(table.rows[1].fields[0], "2");
}

struct MalformedCase {
  const char* file;
  const char* message;  // after "<path>:"
};

class CsvMalformedTest : public testing::TestWithParam<MalformedCase> {};

TEST_P(CsvMalformedTest, IsRefusedNamingTheFileAndLine) {
  const std::string path = kData + "/" + GetParam().file;
  EXPECT_THAT([&] { read_file(path); },
              ThrowsMessage<ParseError>(HasSubstr(path + ":" + GetParam().message)));
}

INSTANTIATE_TEST_SUITE_P(
    Csv, CsvMalformedTest,
    testing::Values(
        // Reported where the quote opens, not at the end of the file it swallowed.
        MalformedCase{"bad_unterminated_quote.csv",
                      "3: field 2: unterminated quoted field (its opening quote is never closed)"},
        MalformedCase{"bad_ragged_row.csv", "3: the row has 3 fields, the header (line 1) has 4"},
        MalformedCase{"bad_quote_in_unquoted.csv", "3: field 2: quote inside an unquoted field"},
        MalformedCase{"bad_text_after_quote.csv",
                      "2: field 1: unexpected 'x' after the closing quote"},
        MalformedCase{"bad_semicolons.csv",
                      "1: the header is one field 'ratio;theta;suction;gap': fields must be "
                      "separated by commas"},
        MalformedCase{"bad_empty.csv", " the file is empty (no header line)"},
        MalformedCase{"no_such_file.csv", " cannot open: No such file or directory"}),
    [](const testing::TestParamInfo<MalformedCase>& param) {
      std::string name = param.param.file;
      return name.substr(0, name.find('.'));
    });

struct TextCase {
  const char* name;
  const char* text;
  std::vector<std::vector<std::string>> rows;
  std::vector<long> lines;
};

class CsvTextTest : public testing::TestWithParam<TextCase> {};

TEST_P(CsvTextTest, FieldsAndLinesAreRead) {
  const TextCase& c = GetParam();
  const Table table = parse(c.text, "text.csv");
  ASSERT_EQ(table.rows.size(), c.rows.size());
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    EXPECT_EQ(table.rows[r].fields, c.rows[r]) << "row " << r;
    EXPECT_EQ(table.rows[r].line, c.lines[r]) << "row " << r;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Csv, CsvTextTest,
    testing::Values(
        TextCase{"LineBreakInsideQuotesCountsALine",
                 "a,b\n\"x\ny\",1\n2,3\n",
                 {{"x\ny", "1"}, {"2", "3"}},
                 {2, 4}},
        TextCase{"CrlfInsideQuotesIsOneLineBreak",
                 "a,b\r\n\"x\r\ny\",1\r\n2,3\r\n",
                 {{"x\ny", "1"}, {"2", "3"}},
                 {2, 4}},
        TextCase{"LoneCarriageReturnEndsALine", "a,b\r1,2\r3,4", {{"1", "2"}, {"3", "4"}}, {2, 3}},
        TextCase{"TrailingCommaIsAnEmptyLastField", "a,b\n1,\n", {{"1", ""}}, {2}},
        TextCase{"QuotedFieldKeepsItsSpaces", "a,b\n \" x \" , y \n", {{" x ", "y"}}, {2}},
        TextCase{"DoubledQuoteIsOneQuote", "a\n\"say \"\"hi\"\"\"\n", {{"say \"hi\""}}, {2}},
        TextCase{"BlankLinesAreSkipped", "\n  \na,b\n\n1,2\n \t \n", {{"1", "2"}}, {5}},
        TextCase{"NoFinalLineEnd", "a,b\n1,2", {{"1", "2"}}, {2}}),
    [](const testing::TestParamInfo<TextCase>& param) { return std::string(param.param.name); });

// RFC 4180 writer of the round trip below: a field is quoted when it must be (separator, quote,
// line break, blanks at an end, empty) or at random otherwise.
std::string write_field(const std::string& field, bool force_quotes) {
  const bool needs = field.empty() || field.find_first_of(",\"\r\n") != std::string::npos ||
                     field.front() == ' ' || field.back() == ' ' || field.front() == '\t' ||
                     field.back() == '\t';
  if (!needs && !force_quotes) return field;
  std::string out = "\"";
  for (char c : field) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

TEST(Csv, RandomTablesRoundTrip) {
  std::mt19937 rng(7);
  const std::string alphabet = "ab1.,\" \t\n";
  const char* line_ends[] = {"\n", "\r\n", "\r"};
  for (int trial = 0; trial < 200; ++trial) {
    const int columns = 1 + static_cast<int>(rng() % 4);
    const int rows = static_cast<int>(rng() % 5);
    std::vector<std::vector<std::string>> table(rows + 1);
    std::string text = rng() % 2 ? "\xEF\xBB\xBF" : "";
    const std::string end = line_ends[rng() % 3];
    for (auto& record : table) {
      for (int k = 0; k < columns; ++k) {
        std::string field;
        for (int n = static_cast<int>(rng() % 6); n > 0; --n)
          field += alphabet[rng() % alphabet.size()];
        record.push_back(field);
        if (k > 0) text += ',';
        // A lone field is always quoted: unquoted, a blank one would be a blank line.
        text += write_field(field, columns == 1 || rng() % 4 == 0);
      }
      text += end;
    }
    const Table parsed = parse(text, "random.csv");
    // Line breaks inside quotes are read as \n whatever the file's line end.
    for (auto& record : table) {
      for (std::string& field : record) {
        std::string normal;
        for (std::size_t i = 0; i < field.size(); ++i) {
          if (field[i] == '\r' && i + 1 < field.size() && field[i + 1] == '\n') continue;
          normal += field[i] == '\r' ? '\n' : field[i];
        }
        field = normal;
      }
    }
    ASSERT_EQ(parsed.header.fields, table[0]) << "trial " << trial << ": " << text;
    ASSERT_EQ(parsed.rows.size(), table.size() - 1) << "trial " << trial << ": " << text;
    for (std::size_t r = 1; r < table.size(); ++r) {
      EXPECT_EQ(parsed.rows[r - 1].fields, table[r]) << "trial " << trial << ": " << text;
    }
  }
}

TEST(Csv, QuotedEmptyLineIsARecordNotABlank) {
  // "" is one empty field: against a two-field header it is a ragged row, not a skipped line.
  EXPECT_THAT([] { parse("a,b\n\"\"\n", "text.csv"); },
              ThrowsMessage<ParseError>(HasSubstr("text.csv:2: the row has 1 fields")));
}

TEST(Csv, ErrorCarriesPathAndLine) {
  EXPECT_THAT(
      [] { parse("a,b\n1,2\n3\n", "points.csv"); },
      testing::Throws<ParseError>(testing::AllOf(testing::Property(&ParseError::path, "points.csv"),
                                                 testing::Property(&ParseError::line, 3))));
}

}  // namespace
}  // namespace csv
