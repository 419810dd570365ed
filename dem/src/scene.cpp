#include "dem/scene.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <system_error>
#include <vector>

#include "dem/capillary.hpp"
#include "pendular/threads.hpp"

namespace dem {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Range {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string text() const {
    auto num = [](double v) {
      return std::isinf(v) ? std::string(v > 0 ? "inf" : "-inf") : fmt::format("{:g}", v);
    };
    return fmt::format("{}{}, {}{}", lo_open ? "(" : "[", num(lo), num(hi), hi_open ? ")" : "]");
  }
};

// Edit distance (insertions, deletions, substitutions) between two short keys.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// Reads one table, remembering which keys were used so that leftovers are reported.
class TableReader {
 public:
  TableReader(const toml::table* table, std::string path) : table_(table), path_(std::move(path)) {}

  bool has(const std::string& key) const { return table_ && table_->contains(key); }

  double number(const std::string& key, double fallback, Range range, bool required = false) {
    const toml::node* node = find_(key, required);
    if (!node) return fallback;
    double v;
    if (auto d = node->value_exact<double>()) {
      v = *d;
    } else if (auto i = node->value_exact<std::int64_t>()) {
      v = static_cast<double>(*i);
    } else {
      throw SceneError(fmt::format("{} must be a number", name_(key)));
    }
    if (std::isnan(v) || !range.contains(v))
      throw SceneError(
          fmt::format("{} = {:g} is out of range; allowed {}", name_(key), v, range.text()));
    return v;
  }

  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo,
                       std::int64_t hi, bool required = false) {
    const toml::node* node = find_(key, required);
    if (!node) return fallback;
    auto i = node->value_exact<std::int64_t>();
    if (!i) throw SceneError(fmt::format("{} must be an integer", name_(key)));
    if (*i < lo || *i > hi)
      throw SceneError(
          fmt::format("{} = {} is out of range; allowed [{}, {}]", name_(key), *i, lo, hi));
    return *i;
  }

  bool boolean(const std::string& key, bool fallback) {
    const toml::node* node = find_(key, false);
    if (!node) return fallback;
    auto b = node->value_exact<bool>();
    if (!b) throw SceneError(fmt::format("{} must be true or false", name_(key)));
    return *b;
  }

  std::string string(const std::string& key, const std::string& fallback, bool required = false) {
    const toml::node* node = find_(key, required);
    if (!node) return fallback;
    auto s = node->value_exact<std::string>();
    if (!s) throw SceneError(fmt::format("{} must be a string", name_(key)));
    return *s;
  }

  /// A file path: like string(), but a key that is present must not be empty (an empty path
  /// would silently mean the key's absence). `absent` says what leaving the key out does.
  std::string path(const std::string& key, const std::string& absent) {
    std::string s = string(key, "");
    if (has(key) && s.empty())
      throw SceneError(
          fmt::format("{} = \"\" must name a file; leave the key out to {}", name_(key), absent));
    return s;
  }

  /// The raw node of `key` (marked as read), or null.
  const toml::node* raw(const std::string& key, bool required = false) {
    return find_(key, required);
  }
  /// Full name of `key` in messages ("capillary.suction").
  std::string name(const std::string& key) const { return name_(key); }

  /// Reports keys that were never read.
  void finish() const {
    if (!table_) return;
    for (const auto& [k, v] : *table_) {
      const std::string key(k.str());
      if (!used_.count(key)) {
        std::string allowed;
        for (const auto& u : known_) allowed += (allowed.empty() ? "" : ", ") + u;
        throw SceneError(fmt::format("unknown key {}; allowed here: {}", name_(key), allowed));
      }
    }
  }

  /// Declares keys as allowed without reading them (used for messages only).
  void mark(const std::string& key) {
    used_.insert(key);
    known_.insert(key);
  }

 private:
  const toml::node* find_(const std::string& key, bool required) {
    known_.insert(key);
    used_.insert(key);
    const toml::node* node = table_ ? table_->get(key) : nullptr;
    if (!node && required) {
      // A misspelt key is both missing and unknown: say so rather than only "missing".
      std::string hint;
      if (table_)
        for (const auto& [k, v] : *table_)
          if (const std::string other(k.str()); edit_distance(other, key) <= 2)
            hint = fmt::format(" (the table has {}: misspelt?)", name_(other));
      throw SceneError(fmt::format("missing required key {}{}", name_(key), hint));
    }
    return node;
  }
  std::string name_(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }

  const toml::table* table_;
  std::string path_;
  std::set<std::string> used_;
  std::set<std::string> known_;
};

const toml::table* subtable(const toml::table& root, const char* key) {
  const toml::node* node = root.get(key);
  if (!node) return nullptr;
  if (!node->is_table()) throw SceneError(fmt::format("[{}] must be a table", key));
  return node->as_table();
}

StageSpec parse_stage(const toml::table& t, std::size_t index) {
  TableReader r(&t, fmt::format("stage[{}]", index));
  StageSpec s;
  const std::string type = r.string("type", "", true);
  if (type == "compress") {
    s.type = StageType::kCompress;
  } else if (type == "load") {
    s.type = StageType::kLoad;
  } else if (type == "save") {
    s.type = StageType::kSave;
  } else {
    throw SceneError(fmt::format(
        "stage[{}].type = \"{}\" is not allowed; allowed: compress, load, save", index, type));
  }
  s.name = r.string("name", type);
  s.friction = r.number("friction", -1.0, {0.0, kInf});
  s.damping = r.number("damping", -1.0, {0.0, 1.0, false, true});
  for (const char* k : {"capillary", "bridges"}) r.mark(k);  // optional; listed in messages
  if (r.has("capillary"))
    s.capillary = r.boolean("capillary", false) ? CapillarySwitch::kOn : CapillarySwitch::kOff;
  if (r.has("bridges")) {
    const std::string b = r.string("bridges", "");
    if (b == "contact") {
      s.bridges = BridgeCreation::kContact;
    } else if (b == "within_rupture") {
      s.bridges = BridgeCreation::kWithinRupture;
    } else {
      throw SceneError(fmt::format(
          "stage[{}].bridges = \"{}\" is not allowed; allowed: contact, within_rupture", index, b));
    }
  }
  switch (s.type) {
    case StageType::kCompress:
      s.pressure = r.number("pressure", 0.0, {0.0, 1e12, true}, true);
      r.mark("stress");
      if (r.has("stress")) {
        const std::string target = r.string("stress", "");
        if (target != "total" && target != "contact")
          throw SceneError(fmt::format(
              "stage[{}].stress = \"{}\" is not allowed; allowed: total, contact", index, target));
        s.contact_pressure = target == "contact";
      }
      s.max_strain_rate = r.number("max_strain_rate", s.max_strain_rate, {0.0, 1e6, true});
      s.stress_tolerance = r.number("stress_tolerance", s.stress_tolerance, {0.0, 1.0, true, true});
      s.unbalanced_force = r.number("unbalanced_force", s.unbalanced_force, {0.0, 1.0, true});
      s.check_every = r.integer("check_every", s.check_every, 1, 1000000000);
      s.max_steps = r.integer("max_steps", s.max_steps, 1, 1000000000000);
      break;
    case StageType::kLoad:
      s.ratio = r.number("R", 0.0, {0.0, 1e6}, true);
      s.strain_rate = r.number("strain_rate", 0.0, {0.0, 1e6, true}, true);
      s.target_strain = r.number("target_strain", 0.0, {0.0, 1.0, true, true}, true);
      s.max_steps = r.integer("max_steps", s.max_steps, 1, 1000000000000);
      break;
    case StageType::kSave:
      s.file = r.string("file", "", true);
      if (s.file.empty()) throw SceneError(fmt::format("stage[{}].file must not be empty", index));
      {
        // Inside the output directory, and not one of the files the run writes itself (a save
        // to "series.csv" replaced the time series with a binary state).
        const std::filesystem::path p(s.file);
        const std::string first = p.begin() == p.end() ? "" : p.begin()->string();
        bool escapes = p.is_absolute() || p.has_root_name();
        for (const auto& part : p) escapes = escapes || part == "..";
        if (escapes || !p.has_filename() || p.filename() == "." || p.filename() == "..")
          throw SceneError(fmt::format(
              "stage[{}].file = \"{}\" must be a file name (or a relative path) inside the output "
              "directory, without '..'",
              index, s.file));
        for (const char* reserved : output_files::kAll)
          if (first == reserved)
            throw SceneError(fmt::format(
                "stage[{}].file = \"{}\" would overwrite the run's own output {}; choose another "
                "name",
                index, s.file, reserved));
      }
      break;
  }
  r.finish();
  return s;
}

void parse_capillary(const toml::table* t, CapillarySpec& c) {
  TableReader r(t, "capillary");
  c.enabled = true;
  const toml::node* su = r.raw("suction", true);
  const std::string su_name = r.name("suction");
  auto suction_value = [&](const toml::node& n, const std::string& what) {
    double v;
    if (auto d = n.value_exact<double>()) {
      v = *d;
    } else if (auto i = n.value_exact<std::int64_t>()) {
      v = static_cast<double>(*i);
    } else {
      throw SceneError(fmt::format("{} must be a number", what));
    }
    if (!CapillarySpec::suction_in_range(v))
      throw SceneError(fmt::format("{} = {:g} is out of range; allowed [0, {:g}] Pa", what, v,
                                   CapillarySpec::kMaxSuction));
    return v;
  };
  if (const toml::array* arr = su->as_array()) {
    if (arr->empty()) throw SceneError(fmt::format("{} must not be an empty schedule", su_name));
    for (std::size_t k = 0; k < arr->size(); ++k) {
      const std::string what = fmt::format("{}[{}]", su_name, k);
      const toml::array* pt = (*arr)[k].as_array();
      if (!pt || pt->size() != 2)
        throw SceneError(
            fmt::format("{} must be a [time, suction] pair (s since capillarity is on, Pa)", what));
      SuctionPoint p;
      if (auto d = (*pt)[0].value<double>()) {
        p.time = *d;
      } else {
        throw SceneError(fmt::format("{} time must be a number", what));
      }
      if (!std::isfinite(p.time) || p.time < 0.0)
        throw SceneError(
            fmt::format("{} time = {:g} is out of range; allowed [0, inf)", what, p.time));
      if (!c.suction.empty() && !(p.time > c.suction.back().time))
        throw SceneError(fmt::format("{} times must increase strictly", su_name));
      p.suction = suction_value((*pt)[1], what + " suction");
      c.suction.push_back(p);
    }
  } else {
    c.suction.push_back({0.0, suction_value(*su, su_name)});
  }
  c.surface_tension =
      r.number("surface_tension", c.surface_tension, {0.0, Capillarity::kMaxSurfaceTension, true});
  c.contact_angle = r.number("contact_angle", c.contact_angle, {0.0, 80.0});
  c.table = r.path("table", "use the output directory's bridge_table.h5");
  c.exact_outputs = r.boolean("exact_outputs", false);
  c.overlap_warning = r.number("overlap_warning", c.overlap_warning, {0.0, 1.0});
  const std::string fusion = r.string("fusion", "none");
  bool known_fusion = false;
  for (MenisciFusion mode :
       {MenisciFusion::kNone, MenisciFusion::kYade, MenisciFusion::kYadeBinary}) {
    if (fusion != menisci_fusion_name(mode)) continue;
    c.fusion = mode;
    known_fusion = true;
  }
  if (!known_fusion)
    throw SceneError(fmt::format(
        "{} = \"{}\" is not allowed; allowed: \"none\" (isolated bridges), \"yade\" (force / "
        "(fusion number + 1)), \"yade_binary\" (no force once a cap overlaps)",
        r.name("fusion"), fusion));
  const toml::node* g = r.raw("generate");
  if (g && !g->is_table()) throw SceneError("[capillary.generate] must be a table");
  TableReader gr(g ? g->as_table() : nullptr, "capillary.generate");
  gr.mark("suction_nodes");
  c.ratio_nodes = static_cast<int>(gr.integer("ratio_nodes", c.ratio_nodes, 4, 4096));
  if (gr.has("suction_nodes"))
    c.suction_nodes = static_cast<int>(gr.integer("suction_nodes", 0, 4, 4096));
  c.gap_nodes = static_cast<int>(gr.integer("gap_nodes", c.gap_nodes, 4, 4096));
  c.gap_min = gr.number("gap_min", c.gap_min, {-0.1, 0.0, false, true});
  c.overlap_factor = gr.number("overlap_factor", c.overlap_factor, {0.0, 1000.0});
  c.range_margin = gr.number("margin", c.range_margin, {0.0, 1.0});
  c.generate_threads = static_cast<int>(gr.integer("threads", 0, 0, pendular::kMaxThreads));
  gr.finish();
  r.finish();
}

}  // namespace

double CapillarySpec::suction_at(double time) const {
  if (suction.empty()) return 0.0;
  if (time <= suction.front().time) return suction.front().suction;
  if (time >= suction.back().time) return suction.back().suction;
  const auto hi = std::upper_bound(suction.begin(), suction.end(), time,
                                   [](double t, const SuctionPoint& p) { return t < p.time; });
  const auto lo = hi - 1;
  const double a = (time - lo->time) / (hi->time - lo->time);
  return lo->suction + a * (hi->suction - lo->suction);
}

double CapillarySpec::suction_min() const {
  double v = suction.empty() ? 0.0 : suction.front().suction;
  for (const auto& p : suction) v = std::min(v, p.suction);
  return v;
}

double CapillarySpec::suction_max() const {
  double v = 0.0;
  for (const auto& p : suction) v = std::max(v, p.suction);
  return v;
}

bool Scene::capillary_on_at(std::size_t index) const {
  if (!capillary.enabled) return false;
  bool any = false, on = false;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    if (stages[k].capillary == CapillarySwitch::kKeep) continue;
    any = true;
    if (k <= index) on = stages[k].capillary == CapillarySwitch::kOn;
  }
  return any ? on : true;
}

const char* stage_type_name(StageType type) {
  switch (type) {
    case StageType::kCompress:
      return "compress";
    case StageType::kLoad:
      return "load";
    case StageType::kSave:
      return "save";
  }
  return "?";
}

Scene parse_scene(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw SceneError(
        fmt::format("{}:{}:{}: TOML syntax error: {}", source, b.line, b.column, e.description()));
  }
  Scene sc;
  sc.source = source;
  sc.text = text;

  TableReader top(&root, "");
  for (const char* k : {"material", "sample", "numerics", "output", "capillary", "stage"})
    top.mark(k);
  top.finish();

  {
    TableReader r(subtable(root, "material"), "material");
    // The bounds keep the time step and the energies representable (a density of 1e-300 or
    // a stiffness of 1e-30 gives NaN stresses).
    sc.density = r.number("density", sc.density, {1e-3, 1e9});
    sc.law.normal_stiffness_per_diameter = r.number(
        "normal_stiffness_per_diameter", sc.law.normal_stiffness_per_diameter,
        {ContactLaw::kMinNormalStiffnessPerDiameter, ContactLaw::kMaxNormalStiffnessPerDiameter});
    sc.law.stiffness_ratio =
        r.number("stiffness_ratio", sc.law.stiffness_ratio, {0.0, ContactLaw::kMaxStiffnessRatio});
    sc.law.friction = r.number("friction", sc.law.friction, {0.0, kInf});
    sc.law.wall_friction = r.number("wall_friction", sc.law.wall_friction, {0.0, kInf});
    r.finish();
  }
  {
    TableReader r(subtable(root, "sample"), "sample");
    sc.state_file = r.path("state", "generate a cloud (sample.count)");
    if (!sc.state_file.empty()) {
      for (const char* k :
           {"count", "diameter_min", "diameter_max", "seed", "cloud_solid_fraction"})
        if (r.has(k))
          throw SceneError(fmt::format("sample.{} cannot be combined with sample.state", k));
    } else {
      sc.cloud.count = static_cast<std::size_t>(r.integer("count", 1000, 1, 100000000));
      sc.cloud.diameter_min = r.number("diameter_min", sc.cloud.diameter_min, {1e-9, 1.0});
      sc.cloud.diameter_max =
          r.number("diameter_max", sc.cloud.diameter_max, {sc.cloud.diameter_min, 1.0});
      sc.cloud.seed = static_cast<std::uint64_t>(
          r.integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
      sc.cloud.solid_fraction =
          r.number("cloud_solid_fraction", sc.cloud.solid_fraction, {0.0, 0.35, true});
    }
    sc.cloud.density = sc.density;
    r.finish();
  }
  {
    TableReader r(subtable(root, "numerics"), "numerics");
    sc.damping = r.number("damping", sc.damping, {0.0, 1.0, false, true});
    sc.time_step_factor = r.number("time_step_factor", sc.time_step_factor, {0.0, 1.0, true});
    sc.verlet_skin = r.number("verlet_skin", sc.verlet_skin, {0.0, 10.0});
    sc.interaction_margin = r.number("interaction_margin", sc.interaction_margin, {0.0, 10.0});
    sc.servo_gain = r.number("servo_gain", sc.servo_gain, {0.0, 1.0, true});
    sc.threads = static_cast<int>(r.integer("threads", 0, 0, pendular::kMaxThreads));
    r.finish();
  }
  {
    TableReader r(subtable(root, "output"), "output");
    constexpr std::int64_t kMax = 1000000000000;
    sc.series_every = r.integer("series_every", sc.series_every, 1, kMax);
    sc.snapshot_every = r.integer("snapshot_every", sc.snapshot_every, 0, kMax);
    sc.snapshots = r.boolean("snapshots", sc.snapshots);
    sc.progress_seconds = r.number("progress_seconds", sc.progress_seconds, {0.0, 1e6});
    sc.checkpoint_every = r.integer("checkpoint_every", sc.checkpoint_every, 0, kMax);
    r.finish();
  }
  if (const toml::node* stages = root.get("stage")) {
    const toml::array* arr = stages->as_array();
    if (!arr) throw SceneError("stage must be an array of tables ([[stage]])");
    for (std::size_t k = 0; k < arr->size(); ++k) {
      const toml::table* t = (*arr)[k].as_table();
      if (!t) throw SceneError(fmt::format("stage[{}] must be a table", k));
      sc.stages.push_back(parse_stage(*t, k));
    }
  }
  if (sc.stages.empty()) throw SceneError("the scene has no [[stage]]; nothing to run");
  if (root.contains("capillary")) parse_capillary(subtable(root, "capillary"), sc.capillary);
  for (std::size_t k = 0; k < sc.stages.size(); ++k) {
    const StageSpec& st = sc.stages[k];
    if (!sc.capillary.enabled && st.capillary != CapillarySwitch::kKeep)
      throw SceneError(
          fmt::format("stage[{}].capillary needs a [capillary] section (suction, table)", k));
    if (st.bridges == BridgeCreation::kWithinRupture && !sc.capillary_on_at(k))
      throw SceneError(fmt::format(
          "stage[{}].bridges = \"within_rupture\" needs capillarity on in that stage", k));
  }
  return sc;
}

Scene load_scene(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw SceneError(fmt::format("the scene file {} is a directory, not a TOML file", path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(fmt::format("cannot open scene file {}", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_scene(ss.str(), path);
}

}  // namespace dem
