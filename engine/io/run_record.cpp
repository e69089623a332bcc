#include "kerf/io/run_record.h"

#include <H5Cpp.h>

#include <algorithm>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

#include "io/bounded_read.h"

namespace kerf {
namespace {

constexpr const char* kFormat = "kerf-run";
constexpr std::int64_t kFormatVersion = 1;
constexpr int kDeflateLevel = 4;

const H5::DataType& int64_type() { return H5::PredType::NATIVE_INT64; }
const H5::DataType& float64_type() { return H5::PredType::NATIVE_DOUBLE; }

H5::StrType utf8_string_type() {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

// A string attribute, replacing one of the same name.
void write_string_attribute(const H5::H5Object& owner, const std::string& name, std::string_view value) {
  if (owner.attrExists(name)) owner.removeAttr(name);
  const H5::StrType type = utf8_string_type();
  H5::Attribute attribute = owner.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  const std::string text(value);
  const char* data = text.c_str();
  attribute.write(type, &data);
}

template <class T>
void write_scalar_attribute(const H5::H5Object& owner, const std::string& name, const H5::DataType& type,
                            T value) {
  if (owner.attrExists(name)) owner.removeAttr(name);
  owner.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, &value);
}

// One column of a table: an extendible, chunked 1D dataset to which rows are appended.
class Column {
 public:
  Column(const H5::Group& group, const char* name, const H5::DataType& type, const char* unit)
      : type_(&type) {
    const hsize_t initial = 0;
    const hsize_t unlimited = H5S_UNLIMITED;
    const H5::DataSpace space(1, &initial, &unlimited);
    H5::DSetCreatPropList properties;
    const hsize_t chunk = RunRecorder::kRowsPerChunk;
    properties.setChunk(1, &chunk);
    properties.setShuffle();
    properties.setDeflate(kDeflateLevel);
    dataset_ = group.createDataSet(name, type, space, properties);
    write_string_attribute(dataset_, "unit", unit);
  }

  void append(const void* data, hsize_t count) {
    if (count == 0) return;
    const hsize_t new_rows = rows_ + count;
    dataset_.extend(&new_rows);
    H5::DataSpace file_space = dataset_.getSpace();
    file_space.selectHyperslab(H5S_SELECT_SET, &count, &rows_);
    const H5::DataSpace memory_space(1, &count);
    dataset_.write(data, *type_, memory_space, file_space);
    rows_ = new_rows;
  }

 private:
  const H5::DataType* type_;
  H5::DataSet dataset_;
  hsize_t rows_ = 0;
};

template <class Row>
struct FieldSpec {
  const char* name;
  const char* unit;
  std::variant<double Row::*, std::int64_t Row::*> member;
};

const FieldSpec<TimeSample> kSampleFields[] = {
    {"t", "s", &TimeSample::t},
    {"steps", "1", &TimeSample::steps},
    {"surface_position_m", "m", &TimeSample::surface_position_m},
    {"removal_rate_m_per_s", "m/s", &TimeSample::removal_rate_m_per_s},
    {"removal_rate_stderr_m_per_s", "m/s", &TimeSample::removal_rate_stderr_m_per_s},
    {"kinetic_j", "J", &TimeSample::kinetic_j},
    {"energy_residual", "1", &TimeSample::energy_residual},
    {"wire_y_m", "m", &TimeSample::wire_y_m},
    {"events", "1", &TimeSample::events},
};

const FieldSpec<EventRow> kEventFields[] = {
    {"t", "s", &EventRow::t},
    {"x_m", "m", &EventRow::x_m},
    {"normal_force_n", "N", &EventRow::normal_force_n},
    {"lateral_length_m", "m", &EventRow::lateral_length_m},
    {"lateral_depth_m", "m", &EventRow::lateral_depth_m},
    {"median_depth_m", "m", &EventRow::median_depth_m},
    {"removed_area_m2", "m^2", &EventRow::removed_area_m2},
    {"grain", "1", &EventRow::grain},
};

// A group of columns, one per field of Row, filled a buffered row at a time.
template <class Row, std::size_t kFields>
class Table {
 public:
  Table(const H5::Group& group, const FieldSpec<Row> (&fields)[kFields]) : fields_(&fields) {
    columns_.reserve(kFields);
    for (const FieldSpec<Row>& field : fields) {
      const bool is_int = std::holds_alternative<std::int64_t Row::*>(field.member);
      columns_.emplace_back(group, field.name, is_int ? int64_type() : float64_type(), field.unit);
    }
    buffer_.reserve(RunRecorder::kRowsPerChunk);
  }

  void add(const Row& row) {
    buffer_.push_back(row);
    if (buffer_.size() >= RunRecorder::kRowsPerChunk) flush();
  }

  // Transposes the buffered rows into one array per column and appends them.
  void flush() {
    if (buffer_.empty()) return;
    std::vector<double> doubles(buffer_.size());
    std::vector<std::int64_t> ints(buffer_.size());
    for (std::size_t f = 0; f < kFields; ++f) {
      const auto& member = (*fields_)[f].member;
      if (const auto* d = std::get_if<double Row::*>(&member)) {
        for (std::size_t i = 0; i < buffer_.size(); ++i) doubles[i] = buffer_[i].**d;
        columns_[f].append(doubles.data(), buffer_.size());
      } else {
        const auto n = std::get<std::int64_t Row::*>(member);
        for (std::size_t i = 0; i < buffer_.size(); ++i) ints[i] = buffer_[i].*n;
        columns_[f].append(ints.data(), buffer_.size());
      }
    }
    buffer_.clear();
  }

 private:
  const FieldSpec<Row> (*fields_)[kFields];
  std::vector<Column> columns_;
  std::vector<Row> buffer_;
};

// A dataset written whole; an empty one gets its shape but no write (HDF5 refuses a null buffer).
void write_dataset(const H5::Group& group, const char* name, const H5::DataType& type,
                   std::span<const hsize_t> dims, const void* data) {
  const H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
  H5::DataSet dataset = group.createDataSet(name, type, space);
  if (space.getSimpleExtentNpoints() > 0) dataset.write(data, type);
}

void write_vertices(const H5::Group& group, const char* name, std::span<const Ring> rings) {
  std::vector<double> xy;
  for (const Ring& ring : rings) {
    for (const auto& vertex : ring) xy.insert(xy.end(), vertex.begin(), vertex.end());
  }
  const hsize_t dims[] = {xy.size() / 2, 2};
  write_dataset(group, name, float64_type(), dims, xy.data());
}

void write_offsets(const H5::Group& group, const char* name, std::span<const Ring> rings) {
  std::vector<std::int64_t> offsets{0};
  for (const Ring& ring : rings) offsets.push_back(offsets.back() + static_cast<std::int64_t>(ring.size()));
  const hsize_t dims[] = {offsets.size()};
  write_dataset(group, name, int64_type(), dims, offsets.data());
}

// A group that remembers the order its links were made in, so readers list 0, 1, ..., 10
// rather than 0, 1, 10, 2.
H5::Group create_ordered_group(const H5::H5File& file, const char* name) {
  const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  if (gcpl < 0) throw H5::PropListIException("create_ordered_group", "H5Pcreate failed");
  const herr_t set = H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  const hid_t id = set < 0 ? -1 : H5Gcreate2(file.getId(), name, H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (id < 0) throw H5::GroupIException("create_ordered_group", std::string("cannot create ") + name);
  H5::Group group(id);  // takes a reference of its own (HDF5 1.10 and later)
  H5Idec_ref(id);
  return group;
}

}  // namespace

Ring ring_of(const ConvexPolygon& polygon) {
  Ring ring;
  ring.reserve(polygon.size());
  for (const Vec2 v : polygon.vertices()) ring.push_back({v.x, v.y});
  return ring;
}

std::vector<Ring> rings_of(std::span<const ConvexPolygon> polygons) {
  std::vector<Ring> rings;
  rings.reserve(polygons.size());
  for (const ConvexPolygon& polygon : polygons) rings.push_back(ring_of(polygon));
  return rings;
}

struct RunRecorder::Impl {
  H5::H5File file;
  H5::Group time_series_group;
  H5::Group events_group;
  H5::Group snapshots_group;
  H5::Group result_group;
  Table<TimeSample, std::size(kSampleFields)> time_series;
  Table<EventRow, std::size(kEventFields)> events;

  explicit Impl(const std::string& path)
      : file(path, H5F_ACC_TRUNC),
        time_series_group(file.createGroup("time_series")),
        events_group(file.createGroup("events")),
        snapshots_group(create_ordered_group(file, "snapshots")),
        result_group(file.createGroup("result")),
        time_series(time_series_group, kSampleFields),
        events(events_group, kEventFields) {
    write_string_attribute(file, "format", kFormat);
    write_scalar_attribute(file, "format_version", int64_type(), kFormatVersion);
    write_scalar_attribute(snapshots_group, "count", int64_type(), std::int64_t{0});
  }

  void flush_rows() {
    time_series.flush();
    events.flush();
  }
};

namespace {

// What went wrong, for a person: the innermost entry of HDF5's error stack (it names the
// system error, e.g. "unable to open file: name = '...', errno = 2, error message = 'No such
// file or directory'"), then the C++ wrapper's summary.
std::string hdf5_error_detail(const H5::Exception& e) {
  std::string innermost;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* error, void* out) -> herr_t {
        if (n == 0 && error->desc != nullptr) *static_cast<std::string*>(out) = error->desc;
        return 0;
      },
      &innermost);
  const std::string summary = e.getDetailMsg();
  if (innermost.empty()) return summary;
  return innermost + " (" + summary + ")";
}

// Runs `f`, turning an HDF5 exception into std::runtime_error naming the file and the call.
template <class F>
void guarded(const std::string& path, const char* what, F&& f) {
  try {
    f();
  } catch (const H5::Exception& e) {
    throw std::runtime_error("run record '" + path + "': " + what + " failed: " + hdf5_error_detail(e));
  }
}

}  // namespace

RunRecorder::RunRecorder(std::string path) : path_(std::move(path)) {
  // Errors are reported by exception; HDF5's own stack print to stderr would only add noise.
  H5::Exception::dontPrint();
  try {
    impl_ = std::make_unique<Impl>(path_);
  } catch (const H5::Exception& e) {
    throw std::runtime_error("cannot create run record '" + path_ + "': " + hdf5_error_detail(e));
  }
}

RunRecorder::~RunRecorder() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; call close() to see the error.
  }
}

RunRecorder::RunRecorder(RunRecorder&&) noexcept = default;
RunRecorder& RunRecorder::operator=(RunRecorder&& other) noexcept {
  if (this != &other) {
    try {
      close();
    } catch (...) {
      // As in the destructor: the file being replaced cannot report its error here.
    }
    path_ = std::move(other.path_);
    impl_ = std::move(other.impl_);
    samples_ = other.samples_;
    events_ = other.events_;
    snapshots_ = other.snapshots_;
  }
  return *this;
}

RunRecorder::Impl& RunRecorder::open_impl(const char* what) {
  if (impl_ == nullptr) throw std::logic_error("run record '" + path_ + "': " + what + " after close()");
  return *impl_;
}

void RunRecorder::set_scene(std::string_view canonical_json) {
  Impl& impl = open_impl("set_scene");
  guarded(path_, "set_scene", [&] {
    if (impl.file.nameExists("scene")) impl.file.unlink("scene");
    const H5::StrType type = utf8_string_type();
    H5::DataSet dataset = impl.file.createDataSet("scene", type, H5::DataSpace(H5S_SCALAR));
    const std::string text(canonical_json);
    const char* data = text.c_str();
    dataset.write(&data, type);
  });
}

void RunRecorder::set_checkpoint(std::span<const std::uint8_t> bytes, double t) {
  Impl& impl = open_impl("set_checkpoint");
  guarded(path_, "set_checkpoint", [&] {
    if (impl.file.nameExists("checkpoint")) impl.file.unlink("checkpoint");
    const hsize_t size = bytes.size();
    H5::DataSet dataset = impl.file.createDataSet("checkpoint", H5::PredType::NATIVE_UINT8, H5::DataSpace(1, &size));
    if (size > 0) dataset.write(bytes.data(), H5::PredType::NATIVE_UINT8);
    H5::Attribute at = dataset.createAttribute("t", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR));
    at.write(H5::PredType::NATIVE_DOUBLE, &t);
  });
}

namespace {

// The scene: one string (checked to be one before it is read into one pointer). Its bytes are
// a heap object of the file, which HDF5 reads only as far as the file goes.
std::string read_scene(const record_io::Source& source, const H5::H5File& file) {
  const H5::DataSet scene = file.openDataSet("scene");
  const H5::DataSpace space = scene.getSpace();
  if (space.getSimpleExtentNpoints() != 1 || scene.getTypeClass() != H5T_STRING) {
    record_io::malformed(source, "scene is not one string");
  }
  const H5::StrType type = utf8_string_type();
  char* text = nullptr;
  scene.read(&text, type);
  std::string out = text != nullptr ? text : "";
  H5::DataSet::vlenReclaim(&text, type, space);
  return out;
}

}  // namespace

RecordedCheckpoint read_recorded_checkpoint(const std::string& path) {
  RecordedCheckpoint out;
  guarded(path, "read_recorded_checkpoint", [&] {
    const record_io::Source source(path);
    H5::H5File file(path, H5F_ACC_RDONLY);
    if (!file.nameExists("scene") || !file.nameExists("checkpoint")) {
      throw std::runtime_error("run record '" + path + "' has no scene or no checkpoint to resume from");
    }
    out.scene = read_scene(source, file);
    const H5::DataSet checkpoint = file.openDataSet("checkpoint");
    out.bytes = record_io::read_whole<std::uint8_t>(source, checkpoint, "checkpoint", H5::PredType::NATIVE_UINT8, 1);
    record_io::read_scalar_attribute(source, checkpoint, "checkpoint", "t", H5::PredType::NATIVE_DOUBLE, &out.t);
  });
  return out;
}

namespace {

// Rings from a snapshot's vertices [N, 2] and offsets [P + 1] (the layout above).
std::vector<Ring> read_rings(const record_io::Source& source, const H5::Group& group, const std::string& vertices_name,
                             const std::string& offsets_name) {
  const std::string at = group.getObjName() + "/";
  const std::vector<double> xy =
      record_io::read_whole<double>(source, group.openDataSet(vertices_name), at + vertices_name, float64_type(), 2, 2);
  const std::vector<std::int64_t> offsets =
      record_io::read_whole<std::int64_t>(source, group.openDataSet(offsets_name), at + offsets_name, int64_type(), 1);
  std::vector<Ring> rings;
  for (std::size_t p = 0; p + 1 < offsets.size(); ++p) {
    if (offsets[p] < 0 || offsets[p + 1] < offsets[p] || static_cast<std::uint64_t>(offsets[p + 1]) > xy.size() / 2) {
      record_io::malformed(source, at + offsets_name + " does not fit its vertices");
    }
    Ring& ring = rings.emplace_back();
    for (std::int64_t v = offsets[p]; v < offsets[p + 1]; ++v) ring.push_back({xy[2 * v], xy[2 * v + 1]});
  }
  return rings;
}

// One /snapshots/<k> group; `t` was read already.
RecordedSnapshot read_snapshot_group(const record_io::Source& source, const H5::Group& group, double t) {
  RecordedSnapshot s;
  s.t = t;
  s.surface = read_rings(source, group, "surface_vertices", "surface_offsets");
  s.grains = read_rings(source, group, "grain_vertices", "grain_offsets");
  const std::vector<double> wire = record_io::read_whole<double>(
      source, group.openDataSet("wire_vertices"), group.getObjName() + "/wire_vertices", float64_type(), 2, 2);
  for (std::size_t v = 0; v + 1 < wire.size(); v += 2) s.wire.push_back({wire[v], wire[v + 1]});
  return s;
}

double snapshot_time(const record_io::Source& source, const H5::Group& group) {
  double t = 0.0;
  record_io::read_scalar_attribute(source, group, group.getObjName(), "t", float64_type(), &t);
  return t;
}

// The number of rows of the time series: t's, once every column is checked to have as many.
hsize_t time_series_rows(const record_io::Source& source, const H5::Group& series) {
  hsize_t rows = 0;
  for (const FieldSpec<TimeSample>& field : kSampleFields) {
    const std::string name = std::string("time_series/") + field.name;
    const hsize_t n = record_io::checked_dims(source, series.openDataSet(field.name), name, 1, sizeof(double))[0];
    if (&field == &kSampleFields[0]) {
      rows = n;
    } else if (n != rows) {
      record_io::malformed(source, name + " has " + std::to_string(n) + " rows; time_series/t has " + std::to_string(rows));
    }
  }
  return rows;
}

// The rows `pick` of a record's time series (checked by time_series_rows), every column.
std::vector<TimeSample> read_sample_rows(const H5::Group& series, const record_io::RowPick& pick) {
  std::vector<TimeSample> out(pick.size());
  for (const FieldSpec<TimeSample>& field : kSampleFields) {
    const H5::DataSet column = series.openDataSet(field.name);
    const auto fill = [&](const auto& values, auto member) {
      for (std::size_t i = 0; i < out.size(); ++i) out[i].*member = values[i];
    };
    if (const auto* d = std::get_if<double TimeSample::*>(&field.member)) {
      fill(record_io::read_rows<double>(column, float64_type(), pick), *d);
    } else {
      fill(record_io::read_rows<std::int64_t>(column, int64_type(), pick), std::get<std::int64_t TimeSample::*>(field.member));
    }
  }
  return out;
}

// The number of leading rows with t < before_t, reading t a chunk at a time up to the first
// row at or after it.
hsize_t rows_before(const H5::Group& series, hsize_t rows, double before_t) {
  const H5::DataSet t = series.openDataSet("t");
  hsize_t k = 0;
  while (k < rows) {
    const hsize_t block = std::min<hsize_t>(RunRecorder::kRowsPerChunk, rows - k);
    const std::vector<double> values = record_io::read_rows<double>(t, float64_type(), {k, 1, block});
    for (const double x : values) {
      if (!(x < before_t)) return k;
      ++k;
    }
  }
  return k;
}

}  // namespace

RecordedHistory read_recorded_history(const std::string& path, double before_t) {
  RecordedHistory out;
  guarded(path, "read_recorded_history", [&] {
    const record_io::Source source(path);
    H5::H5File file(path, H5F_ACC_RDONLY);
    const H5::Group series = file.openGroup("time_series");
    const hsize_t rows = time_series_rows(source, series);
    out.samples = read_sample_rows(series, {0, 1, rows_before(series, rows, before_t)});
    const H5::Group snapshots = file.openGroup("snapshots");
    for (int k = 0;; ++k) {
      const std::string name = std::to_string(k);
      if (!snapshots.nameExists(name)) break;
      const H5::Group group = snapshots.openGroup(name);
      const double snapshot_t = snapshot_time(source, group);
      if (!(snapshot_t < before_t)) break;
      out.snapshots.push_back(read_snapshot_group(source, group, snapshot_t));
    }
  });
  return out;
}

RecordedSnapshotAt read_recorded_snapshot(const std::string& path, std::int64_t index) {
  RecordedSnapshotAt out;
  guarded(path, "read_recorded_snapshot", [&] {
    const record_io::Source source(path);
    H5::H5File file(path, H5F_ACC_RDONLY);
    const H5::Group snapshots = file.openGroup("snapshots");
    record_io::read_scalar_attribute(source, snapshots, "snapshots", "count", int64_type(), &out.count);
    // The count is the number of groups written: no more than the group holds.
    const auto groups = static_cast<std::int64_t>(snapshots.getNumObjs());
    if (out.count < 0 || out.count > groups) {
      record_io::malformed(source, "snapshots attribute count = " + std::to_string(out.count) +
                                       " is out of range; the group holds " + std::to_string(groups));
    }
    out.index = index < 0 ? (index < -out.count ? -1 : out.count + index) : index;
    if (out.index < 0 || out.index >= out.count) return;
    const H5::Group group = snapshots.openGroup(std::to_string(out.index));
    out.snapshot = read_snapshot_group(source, group, snapshot_time(source, group));
  });
  return out;
}

RecordedTimeSeries read_recorded_time_series(const std::string& path, std::int64_t max_rows) {
  if (max_rows < 2) {
    throw std::invalid_argument("read_recorded_time_series: max_rows = " + std::to_string(max_rows) +
                                " is below 2 (a curve needs its first and last rows)");
  }
  RecordedTimeSeries out;
  guarded(path, "read_recorded_time_series", [&] {
    const record_io::Source source(path);
    H5::H5File file(path, H5F_ACC_RDONLY);
    const H5::Group series = file.openGroup("time_series");
    out.count = static_cast<std::int64_t>(time_series_rows(source, series));
    if (out.count == 0) return;
    // ceil((count - 1) / (max_rows - 1)) rows a step: the steps below the last row, and the last,
    // make at most max_rows.
    out.stride = out.count <= max_rows ? 1 : (out.count - 1 + max_rows - 2) / (max_rows - 1);
    // Rows 0, stride, ... below the last, then the last.
    const auto below_last = static_cast<hsize_t>((out.count - 1 + out.stride - 1) / out.stride);
    out.samples = read_sample_rows(series, {0, static_cast<hsize_t>(out.stride), below_last, true,
                                            static_cast<hsize_t>(out.count - 1)});
  });
  return out;
}

void RunRecorder::add_sample(const TimeSample& sample) {
  Impl& impl = open_impl("add_sample");
  guarded(path_, "add_sample", [&] { impl.time_series.add(sample); });
  ++samples_;
}

void RunRecorder::add_event(const EventRow& event) {
  Impl& impl = open_impl("add_event");
  guarded(path_, "add_event", [&] { impl.events.add(event); });
  ++events_;
}

void RunRecorder::add_snapshot(double t, std::span<const Ring> surface, std::span<const Ring> grains,
                               const Ring& wire) {
  Impl& impl = open_impl("add_snapshot");
  guarded(path_, "add_snapshot", [&] {
    H5::Group group = impl.snapshots_group.createGroup(std::to_string(snapshots_));
    write_scalar_attribute(group, "t", float64_type(), t);
    write_vertices(group, "surface_vertices", surface);
    write_offsets(group, "surface_offsets", surface);
    write_vertices(group, "grain_vertices", grains);
    write_offsets(group, "grain_offsets", grains);
    write_vertices(group, "wire_vertices", std::span<const Ring>(&wire, 1));
    write_scalar_attribute(impl.snapshots_group, "count", int64_type(), snapshots_ + 1);
  });
  ++snapshots_;
}

void RunRecorder::set_result(const std::string& key, double value) {
  Impl& impl = open_impl("set_result");
  guarded(path_, "set_result", [&] { write_scalar_attribute(impl.result_group, key, float64_type(), value); });
}

void RunRecorder::set_result(const std::string& key, std::int64_t value) {
  Impl& impl = open_impl("set_result");
  guarded(path_, "set_result", [&] { write_scalar_attribute(impl.result_group, key, int64_type(), value); });
}

void RunRecorder::set_result(const std::string& key, std::string_view value) {
  Impl& impl = open_impl("set_result");
  guarded(path_, "set_result", [&] { write_string_attribute(impl.result_group, key, value); });
}

void RunRecorder::flush() {
  Impl& impl = open_impl("flush");
  guarded(path_, "flush", [&] {
    impl.flush_rows();
    impl.file.flush(H5F_SCOPE_GLOBAL);
  });
}

void RunRecorder::close() {
  if (impl_ == nullptr) return;
  // The file is released whatever happens: a failed close must not leave it open.
  std::unique_ptr<Impl> impl = std::move(impl_);
  guarded(path_, "close", [&] {
    impl->flush_rows();
    // Close the groups and datasets first, so that closing the file really closes it and
    // reports what that costs (HDF5 otherwise defers it to the last open object).
    H5::H5File file = impl->file;
    impl.reset();
    file.close();
  });
}

}  // namespace kerf
