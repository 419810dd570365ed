#include "io.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <ostream>
#include <regex>
#include <stdexcept>

#include "csv/csv_reader.hpp"

namespace bridge::cli {

std::string format_double(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{}", value);
}

namespace {

// parse_number's grammar; `integer` also refuses a fraction and an exponent.
bool is_decimal(const std::string& text, bool integer) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  auto digits = [&] {
    const std::size_t start = i;
    while (i < n && text[i] >= '0' && text[i] <= '9') ++i;
    return i - start;
  };
  if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t mantissa = digits();
  if (!integer && i < n && text[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (!integer && i < n && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == n;
}

// inf, infinity and nan (any case, signed): let through so that the range check of the option
// reports them with its allowed range, which says more than "not a decimal number".
bool is_special(const std::string& text) {
  std::string word = text.substr(!text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0);
  for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return word == "inf" || word == "infinity" || word == "nan";
}

}  // namespace

double parse_number(const std::string& text, const std::string& option) {
  if (!is_decimal(text, false) && !is_special(text)) {
    throw UsageError(option + ": '" + text + "' is not a decimal number");
  }
  // from_chars takes no leading '+'; the grammar is already checked.
  const char* first = text.data() + (text.front() == '+' ? 1 : 0);
  double value = 0;
  const auto [end, error] = std::from_chars(first, text.data() + text.size(), value);
  if (error == std::errc::result_out_of_range) {
    throw UsageError(option + ": '" + text + "' is beyond the range of a double");
  }
  if (error != std::errc() || end != text.data() + text.size()) {
    throw UsageError(option + ": '" + text + "' is not a decimal number");
  }
  return value;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& option) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    if (item.empty()) {
      throw UsageError(fmt::format(
          "{}: item {} of '{}' is empty (expected comma-separated numbers, e.g. 1,10,100)", option,
          values.size() + 1, text));
    }
    values.push_back(parse_number(item, option));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return values;
}

void check_range(const std::string& option, double value, double lo, double hi,
                 const std::string& range) {
  if (!(value >= lo && value <= hi)) {
    throw UsageError(option + " = " + format_double(value) + " is outside the allowed range " +
                     range);
  }
}

namespace {

// The allowed range an option's help text gives, "[2, 1e6]" or "(0, 1]" (the first bracket
// pair holding two numbers), or "" if it gives none.
std::string help_range(const std::string& help) {
  static const std::regex range(R"([\[(]-?[0-9][0-9.e+]*, -?[0-9][0-9.e+]*[\])])");
  std::smatch match;
  return std::regex_search(help, match, range) ? match.str() : std::string();
}

// An integer beyond int, which CLI11 could only report as "Could not convert".
bool beyond_int(const std::string& text) {
  long long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error != std::errc() || value < std::numeric_limits<int>::min() ||
         value > std::numeric_limits<int>::max();
}

}  // namespace

void require_decimal_numbers(CLI::App& app) {
  for (CLI::App* command : app.get_subcommands({})) {
    for (CLI::Option* option : command->get_options({})) {
      const std::string type = option->get_type_name();
      const bool integer = type == "INT" || type == "UINT";
      const bool non_negative = type == "UINT";
      if (!integer && type != "FLOAT") continue;
      // Every INT option's range lies within int: a value beyond it is outside that range.
      const std::string range = type == "INT" ? help_range(option->get_description()) : "";
      // transform, not check: it runs before the other validators and may rewrite the text
      // (check hands its validators a copy).
      option->transform(CLI::Validator(
          [integer, non_negative, range](std::string& text) -> std::string {
            if (!is_decimal(text, integer) && (integer || !is_special(text))) {
              return "'" + text + "' is not a decimal " + (integer ? "integer" : "number");
            }
            if (non_negative && text.front() == '-') return "'" + text + "' is negative";
            if (integer) {
              // CLI11 reads integers with strtoll base 0: drop the leading zeros (and '+') that
              // would make it octal.
              const bool negative = text.front() == '-';
              const std::size_t first = text.find_first_not_of("+-0");
              const std::string given = text;
              text = first == std::string::npos ? "0" : (negative ? "-" : "") + text.substr(first);
              if (!range.empty() && beyond_int(text)) {
                return fmt::format("'{}' is outside the allowed range {}", given, range);
              }
            }
            return std::string();
          },
          ""));
    }
  }
}

BatchPoint to_batch_point(const InputRow& row) {
  return {{row.ratio, row.theta_deg * std::numbers::pi / 180.0, row.suction}, row.gap};
}

void validate_row(const InputRow& row) {
  const BatchPoint point = to_batch_point(row);
  point.params.validate_imposed_suction();
  if (!(point.gap >= -0.1 && std::isfinite(point.gap))) {
    throw std::invalid_argument("gap = " + format_double(row.gap) +
                                " is outside the allowed range [-0.1, inf) (D/R1)");
  }
}

namespace {

// JSON has no NaN/inf: a quantity that is not computed is null (as nlohmann::json writes a
// non-finite double).
nlohmann::ordered_json json_number(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json();
}

}  // namespace

ResultRecord record_of(const BridgeResult& result) {
  ResultRecord record;
  record.status = to_string(result.status);
  record.reason = result.reason;
  record.has_bridge = result.status == Status::kOk;
  record.rupture_known = result.status == Status::kOk || result.status == Status::kNoBridge;
  record.quantities = result.quantities;
  record.stats = &result.stats;
  return record;
}

namespace {

bool known(const ResultRecord& record, std::string_view name) {
  return record.has_bridge || (record.rupture_known && name == "rupture_gap");
}

}  // namespace

std::string to_json(const InputRow& row, const ResultRecord& record) {
  nlohmann::ordered_json out;
  out["ratio"] = json_number(row.ratio);
  out["theta"] = json_number(row.theta_deg);
  out["suction"] = json_number(row.suction);
  out["gap"] = json_number(row.gap);
  out["status"] = record.status;
  if (!record.reason.empty()) out["reason"] = record.reason;
  for (const auto& info : tables::kQuantities) {
    const double value = record.quantities.*info.member;
    out[std::string(info.name)] =
        known(record, info.name) ? json_number(value) : nlohmann::ordered_json();
  }
  if (record.stats != nullptr) {
    const SolverStats& st = *record.stats;
    out["stats"] = {{"profiles", st.profiles},
                    {"steps", st.steps},
                    {"rhs_evals", st.rhs_evals},
                    {"force_drift", json_number(st.force_drift)}};
  }
  // Invalid UTF-8 in a reason (a file name) is replaced, not an exception.
  return out.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

void write_csv_header(std::ostream& out, bool with_stats) {
  out << "ratio,theta,suction,gap,status";
  for (const auto& info : tables::kQuantities) out << ',' << info.name;
  if (with_stats) out << ",profiles,steps,rhs_evals,force_drift";
  out << ",reason\n";
}

void write_csv_row(std::ostream& out, const InputRow& row, const ResultRecord& record) {
  out << format_double(row.ratio) << ',' << format_double(row.theta_deg) << ','
      << format_double(row.suction) << ',' << format_double(row.gap) << ',' << record.status;
  for (const auto& info : tables::kQuantities) {
    out << ',' << (known(record, info.name) ? format_double(record.quantities.*info.member) : "");
  }
  if (record.stats != nullptr) {
    const SolverStats& st = *record.stats;
    out << ',' << st.profiles << ',' << st.steps << ',' << st.rhs_evals << ','
        << format_double(st.force_drift);
  }
  std::string reason = record.reason;
  for (char& c : reason) {
    if (c == ',' || c == '\n' || c == '"') c = ';';
  }
  out << ',' << reason << '\n';
}

std::vector<InputRow> read_points_csv(const std::string& path) {
  csv::Table table;
  try {
    table = csv::read_file(path);
  } catch (const csv::ParseError& e) {
    throw UsageError(std::string("--input: ") + e.what());
  }
  const std::array<std::string, 4> names{"ratio", "theta", "suction", "gap"};
  std::array<std::size_t, 4> column{};
  const std::vector<std::string>& header = table.header.fields;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto it = std::find(header.begin(), header.end(), names[k]);
    if (it == header.end()) {
      throw UsageError("--input: '" + path + "' has no column '" + names[k] +
                       "' (needs ratio,theta,suction,gap; theta in degrees)");
    }
    if (std::find(it + 1, header.end(), names[k]) != header.end()) {
      throw UsageError("--input: '" + path + "' has two columns '" + names[k] + "'");
    }
    column[k] = static_cast<std::size_t>(it - header.begin());
  }
  std::vector<InputRow> rows;
  rows.reserve(table.rows.size());
  for (const csv::Record& record : table.rows) {
    const std::string line = "--input: " + path + ":" + std::to_string(record.line) + ": ";
    std::array<double, 4> values{};
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string where = line + "column '" + names[k] + "'";
      const std::string& cell = record.fields[column[k]];
      if (cell.empty()) throw UsageError(where + " is empty");
      // The command line's rules: stod alone would read "0x10" as 16.
      values[k] = parse_number(cell, where);
    }
    InputRow row{values[0], values[1], values[2], values[3], record.line};
    try {
      validate_row(row);
    } catch (const std::invalid_argument& e) {
      throw UsageError(line + e.what());
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace bridge::cli
