#include "experiments/triaxial_state.h"

#include <cmath>
#include <type_traits>

#include "hertzmorph/input_error.h"

namespace hertzmorph::experiments::triaxial_detail {
namespace {

const std::string kWhere = "checkpoint driver state: ";

std::string described(const Json& v) {
  return v.is_structured() ? std::string("a JSON ") + v.type_name() : v.dump();
}

// A number of the checkpoint in its range, else an InputError naming it, the value and the range.
double checked_number(const Json& v, const std::string& key, const Range& range) {
  if (!v.is_number())
    throw InputError(kWhere + key + " must be a number in " + range.to_string() + ", got " + described(v));
  return require(kWhere + key, v.get<double>(), range);
}

// A count of the checkpoint: a JSON integer in [0, high].
std::uint64_t checked_count(const Json& v, const std::string& key, double high) {
  if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<std::int64_t>() < 0))
    throw InputError(kWhere + key + " must be an integer in [0, " + format_number(high) + "], got " + described(v));
  const std::uint64_t value = v.get<std::uint64_t>();
  if (static_cast<double>(value) > high)
    throw InputError(kWhere + key + " = " + std::to_string(value) + " is out of range; valid range is [0, " +
                     format_number(high) + "]");
  return value;
}

// The range of a count field: the integers [0, high].
struct CountRange {
  double high;
};

// The driver's scalars, each once: its key, its member and its range. to_json writes them and
// from_json reads and checks them through these lists, in this order. The first list is where the
// run stands and the sample's reference quantities (checked against each other before the second
// is read), the second the shearing's progress and its running maxima.
template <class State, class Field>
void for_each_reference_scalar(State& d, Field&& field) {
  field("stage", d.stage, CountRange{kShearing});  // a finished run has no checkpoint
  field("stage_steps", d.stage_steps, CountRange{kMaxTriaxialSteps});
  field("timestep", d.timestep, open_closed(0.0, 1.0, "s"));
  field("solid_volume", d.solid_volume, positive("m^3"));
  field("mean_diameter", d.mean_diameter, positive("m"));
  field("porosity_initial", d.porosity_initial, open_open(0.0, 1.0));
  field("box_initial", d.box_initial, positive("m"));
  field("height0", d.height0, non_negative("m"));
  field("volume0", d.volume0, non_negative("m^3"));
  field("closing_speed", d.closing_speed, non_negative("m/s"));
}

template <class State, class Field>
void for_each_progress_scalar(State& d, Field&& field) {
  field("next_output", d.next_output, non_negative());
  field("next_snapshot", d.next_snapshot, CountRange{kSnapshots});
  field("wall_time", d.wall_time, non_negative("s"));
  field("lateral_error_max", d.lateral_error_max, non_negative());
  field("lateral_wall_error_max", d.lateral_wall_error_max, non_negative());
  field("inertial_number_max", d.inertial_number_max, non_negative());
  field("stress_agreement_max", d.stress_agreement_max, non_negative());
}

// A history row of the checkpoint: kHistoryColumns finite numbers, the stage an index 0-3.
TriaxialHistoryRow checked_row(const Json& row, std::size_t r) {
  const std::string name = "rows[" + std::to_string(r) + "]";
  if (!row.is_array() || row.size() != kHistoryColumns)
    throw InputError(kWhere + name + " must hold " + std::to_string(kHistoryColumns) + " numbers");
  const auto& columns = history_column_names();
  HistoryValues values{};
  for (std::size_t k = 0; k < kHistoryColumns; ++k)
    values[k] = checked_number(row[k], name + "[" + columns[k] + "]",
                               k == kStageColumn ? closed_closed(0.0, kDone) : any_finite());
  if (values[kStageColumn] != std::floor(values[kStageColumn]))
    throw InputError(kWhere + name + "[stage] must be a stage index 0-3");
  return history_row_from_values(values);
}

}  // namespace

void from_json(const Json& j, StageRecord& s) {
  s = StageRecord{j.at("name"), j.at("ended_by"), checked_count(j.at("steps"), "stages[].steps", kMaxTriaxialSteps),
                  checked_number(j.at("unbalanced_force_ratio"), "stages[].unbalanced_force_ratio", non_negative()),
                  checked_number(j.at("porosity"), "stages[].porosity", closed_closed(0.0, 1.0)),
                  checked_number(j.at("mean_stress"), "stages[].mean_stress", any_finite("Pa")), std::nullopt};
  if (const auto it = j.find("porosity_interior"); it != j.end() && !it->is_null())
    s.porosity_interior = checked_number(*it, "stages[].porosity_interior", closed_closed(0.0, 1.0));
}

void to_json(Json& j, const DriverState& d) {
  j = Json::object();
  auto write = [&j](const char* key, const auto& value, const auto&) { j[key] = value; };
  for_each_reference_scalar(d, write);
  for_each_progress_scalar(d, write);
  j["stages"] = d.stages;
  j["rows"] = d.rows;
  j["fabric"] = d.fabric;
  Json frames = Json::array();
  for (const io::PvdEntry& f : d.frames) frames.push_back({{"time", f.time}, {"file", f.file}, {"part", f.part}});
  j["frames"] = frames;
}

void from_json(const Json& j, DriverState& out) {
  auto read = [&j](const char* key, auto& value, const auto& range) {
    if constexpr (std::is_same_v<std::decay_t<decltype(range)>, CountRange>)
      value = static_cast<std::decay_t<decltype(value)>>(checked_count(j.at(key), key, range.high));
    else
      value = checked_number(j.at(key), key, range);
  };
  try {
    DriverState d;
    for_each_reference_scalar(d, read);
    if (d.stage == kShearing && !(d.height0 > 0.0 && d.volume0 > 0.0 && d.closing_speed > 0.0))
      throw InputError(kWhere + "shearing needs height0, volume0 and closing_speed > 0");
    for_each_progress_scalar(d, read);
    const Json& stages = j.at("stages");
    if (!stages.is_array() || stages.size() > static_cast<std::size_t>(d.stage))
      throw InputError(kWhere + "stages must be an array of the stages finished before stage " + std::to_string(d.stage));
    for (const Json& st : stages) d.stages.push_back(st.get<StageRecord>());
    const Json& rows = j.at("rows");
    if (!rows.is_array()) throw InputError(kWhere + "rows must be an array");
    for (std::size_t r = 0; r < rows.size(); ++r) d.rows.push_back(checked_row(rows[r], r));
    for (const Json& f : j.at("fabric")) {
      if (!f.is_array() || f.size() != 2) throw InputError(kWhere + "fabric entries must be [axial strain, value]");
      d.fabric.emplace_back(checked_number(f[0], "fabric[][0]", any_finite()), checked_number(f[1], "fabric[][1]", any_finite()));
    }
    for (const Json& f : j.at("frames")) {
      const std::string file = f.at("file");
      if (file.empty() || file.find('/') != std::string::npos || file.find("..") != std::string::npos)
        throw InputError(kWhere + "frames[].file '" + file + "' must be a file name in vtu/");
      d.frames.push_back({checked_number(f.at("time"), "frames[].time", non_negative("s")), file,
                          static_cast<int>(checked_count(f.at("part"), "frames[].part", 2))});  // bodies, contacts, cell
    }
    out = std::move(d);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(kWhere + e.what());
  }
}

}  // namespace hertzmorph::experiments::triaxial_detail
