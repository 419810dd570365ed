#pragma once
// Text formats of the bridgegen CLI: JSON objects and CSV rows of results,
// and the CSV reader of batch inputs.

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "bridgegen/batch.hpp"
#include "output_file.hpp"

namespace CLI {  // NOLINT(readability-identifier-naming): CLI11's namespace
class App;
}

namespace bridge::cli {

/// Thrown for bad user input; main() turns it into exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A point as the user gave it (θ in degrees), kept for echoing in outputs.
struct InputRow {
  double ratio = 0;
  double theta_deg = 0;
  double suction = 0;
  double gap = 0;
  long line = 0;  ///< line in the --input file (for messages); 0 on the command line
};

BatchPoint to_batch_point(const InputRow& row);
/// Checks the row through the solver's own validation; names the CLI option.
void validate_row(const InputRow& row);

/// What any source of bridge quantities (a solve, a table lookup) reports.
struct ResultRecord {
  std::string status;
  std::string reason;
  bool has_bridge = false;     ///< every quantity is valid
  bool rupture_known = false;  ///< rupture_gap is valid (also without a bridge)
  tables::BridgeQuantities quantities;
  const SolverStats* stats = nullptr;  ///< solver statistics, when there are any
};
ResultRecord record_of(const BridgeResult& result);

std::string to_json(const InputRow& row, const ResultRecord& record);
void write_csv_header(std::ostream& out, bool with_stats);
void write_csv_row(std::ostream& out, const InputRow& row, const ResultRecord& record);

/// Reads columns ratio,theta,suction,gap (any order, extra columns ignored).
/// Throws UsageError naming the file, line and column on any problem.
std::vector<InputRow> read_points_csv(const std::string& path);

/// Shortest round-trip representation of a double.
std::string format_double(double value);

/// A number as a user types it in decimal: an optional sign, digits with an optional fraction
/// and exponent; inf and nan are read too, for the option's range check to report. Throws
/// UsageError naming `option` and the text for anything else (empty, hex, blanks, trailing
/// characters) and for values beyond the range of a double.
double parse_number(const std::string& text, const std::string& option);
/// Comma-separated parse_number items, at least one; an empty item is an error naming its
/// position, so "10," and ",10" are both refused.
std::vector<double> parse_number_list(const std::string& text, const std::string& option);

/// Throws UsageError "<option> = <value> is outside the allowed range <range>" unless
/// lo <= value <= hi (NaN is outside every range). `range` spells the bounds for the message.
void check_range(const std::string& option, double value, double lo, double hi,
                 const std::string& range);

/// Makes every number option of the subcommands of `app` decimal-only (parse_number's rules;
/// integers without fraction, exponent, inf or nan): CLI11 alone reads "" as 0, "0x10" as 16 and
/// "010" as the octal 8. Call after the subcommands are registered.
void require_decimal_numbers(CLI::App& app);

}  // namespace bridge::cli
