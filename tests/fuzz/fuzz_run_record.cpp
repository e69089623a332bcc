// Feeds run records to the readers (kerf/io/run_record.h): read_recorded_checkpoint,
// read_recorded_history, read_recorded_snapshot and read_recorded_time_series, as the server
// reads a record a remote worker uploaded.
//
// Why not raw bytes: HDF5's own parser is not fuzz-clean. Fed mutated bytes of a real record,
// it loops for ever inside the library (H5G__stab_lookup / H5HL_protect, under H5Lexists: a
// corrupted symbol table), and h5py on the same file hangs the same way; kerf cannot prevent
// that short of not using HDF5, so such a fuzzer would only report HDF5's bugs. Instead every
// input is a valid HDF5 file: a real small record, written by RunRecorder, then edited through
// HDF5's own API as the input says: datasets replaced by ones of another type, rank, extent
// (up to 2^40 rows, declared but not written), layout, chunk size and contents, datasets and
// groups removed, attributes (snapshots' count, t, the checkpoint's t) replaced. What is
// fuzzed is kerf's reading of what a well-formed file declares and holds.
//
// A bug: a crash, undefined behaviour, a hang, an allocation beyond the readers' caps (libFuzzer's
// -rss_limit_mb / -malloc_limit_mb catch it), or an exception other than std::runtime_error
// escaping a reader.
#include <H5Cpp.h>
#include <fuzzer/FuzzedDataProvider.h>
#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "kerf/io/run_record.h"

namespace {

// One file for the process, rewritten for every input: in /dev/shm when there is one (no disk
// traffic), else the temporary directory.
std::string make_path() {
  const std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : P_tmpdir;
  return dir + "/kerf_fuzz_run_record_" + std::to_string(getpid()) + ".h5";
}
const std::string& record_path() {
  static const std::string path = make_path();
  return path;
}

// A real record, small: samples, events, two snapshots, a checkpoint, results.
void write_base_record(const std::string& path) {
  kerf::RunRecorder r(path);
  r.set_scene(R"({"seed":1})");
  for (int i = 0; i < 5; ++i) {
    kerf::TimeSample s;
    s.t = (i + 1) * 1e-8;
    s.steps = 16 * i;
    s.events = i / 2;
    r.add_sample(s);
  }
  r.add_event({1e-8, 1e-5, 0.1, 1e-6, 1e-7, 2e-7, 1e-13, 2});
  const kerf::Ring square = {{0.0, 0.0}, {1e-5, 0.0}, {1e-5, 1e-5}, {0.0, 1e-5}};
  const kerf::Ring triangle = {{0.0, 2e-5}, {1e-5, 2e-5}, {0.0, 3e-5}};
  const std::vector<kerf::Ring> surface = {square, square};
  const std::vector<kerf::Ring> grains = {triangle};
  r.add_snapshot(1e-8, surface, grains, square);
  r.add_snapshot(3e-8, surface, grains, triangle);
  const std::vector<std::uint8_t> checkpoint(64, 0xab);
  r.set_checkpoint(checkpoint, 3e-8);
  r.set_result("removal_rate_m_per_s", 1e-9);
  r.close();
}

// The datasets and the groups the readers open.
constexpr const char* kDatasets[] = {
    "scene",
    "checkpoint",
    "time_series/t",
    "time_series/steps",
    "time_series/surface_position_m",
    "time_series/events",
    "time_series/wire_y_m",
    "snapshots/0/surface_vertices",
    "snapshots/0/surface_offsets",
    "snapshots/0/grain_vertices",
    "snapshots/0/grain_offsets",
    "snapshots/0/wire_vertices",
    "snapshots/1/surface_offsets",
    "snapshots/1/grain_vertices",
    "snapshots/2/wire_vertices",
};
constexpr const char* kObjects[] = {"snapshots", "snapshots/0", "snapshots/1", "time_series", "checkpoint"};
constexpr const char* kAttributes[] = {"count", "t", "unit", "format_version"};

H5::DataType pick_type(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 6)) {
    case 0: return H5::PredType::NATIVE_DOUBLE;
    case 1: return H5::PredType::NATIVE_INT64;
    case 2: return H5::PredType::NATIVE_UINT8;
    case 3: return H5::PredType::NATIVE_INT32;
    case 4: return H5::PredType::NATIVE_FLOAT;
    case 5: return H5::StrType(H5::PredType::C_S1, H5T_VARIABLE);
    default: return H5::StrType(H5::PredType::C_S1, in.ConsumeIntegralInRange<std::size_t>(1, 16));
  }
}

// A dimension: mostly small, sometimes one a file of kilobytes cannot hold.
hsize_t pick_extent(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 3)) {
    case 0: return in.ConsumeIntegralInRange<hsize_t>(0, 4);
    case 1: return in.ConsumeIntegralInRange<hsize_t>(0, 64);
    case 2: return in.ConsumeIntegralInRange<hsize_t>(0, 5000);
    default: return hsize_t{1} << in.ConsumeIntegralInRange(10, 40);
  }
}

H5::LinkCreatPropList with_parents() {
  H5::LinkCreatPropList list;
  H5Pset_create_intermediate_group(list.getId(), 1);
  return list;
}

// Replaces `name` by a dataset of the input's making; writes the input's bytes into it when it
// is small, leaves it declared but unwritten when not.
void replace_dataset(H5::H5File& file, const char* name, FuzzedDataProvider& in) {
  if (file.nameExists(name)) file.unlink(name);
  const H5::DataType type = pick_type(in);
  const int rank = in.ConsumeIntegralInRange(0, 3);
  // Written datasets get small chunks (HDF5 buffers a whole chunk to write one); unwritten ones
  // may declare chunks far beyond the readers' cap.
  const bool written = in.ConsumeBool();
  std::array<hsize_t, 3> dims{}, chunk{}, max_dims{};
  hsize_t elements = 1;
  for (int k = 0; k < rank; ++k) {
    dims[k] = pick_extent(in);
    max_dims[k] = in.ConsumeBool() ? H5S_UNLIMITED : dims[k];
    chunk[k] = in.ConsumeIntegralInRange<hsize_t>(1, written ? 64 : 1 << 20);
    elements = dims[k] == 0 || elements > (hsize_t{1} << 40) / dims[k] ? (dims[k] == 0 ? 0 : hsize_t{1} << 41) : elements * dims[k];
  }
  const H5::DataSpace space = rank == 0 ? H5::DataSpace(H5S_SCALAR) : H5::DataSpace(rank, dims.data(), max_dims.data());
  H5::DSetCreatPropList properties;
  const int layout = in.ConsumeIntegralInRange(0, 2);
  if (rank > 0 && (layout == 1 || max_dims[0] == H5S_UNLIMITED || max_dims[1] == H5S_UNLIMITED || max_dims[2] == H5S_UNLIMITED)) {
    properties.setChunk(rank, chunk.data());
    if (in.ConsumeBool()) properties.setDeflate(1);
  } else if (layout == 2 && elements * type.getSize() < 32 * 1024) {
    properties.setLayout(H5D_COMPACT);
  }
  H5::DataSet dataset = file.createDataSet(name, type, space, properties, H5::DSetAccPropList::DEFAULT, with_parents());
  if (type.getClass() == H5T_STRING && type.isVariableStr()) {
    if (elements == 1) {
      const std::string text = in.ConsumeRandomLengthString(256);
      const char* data = text.c_str();
      dataset.write(&data, type);
    }
    return;
  }
  const std::size_t bytes = static_cast<std::size_t>(elements) * type.getSize();
  if (written && elements > 0 && bytes <= 64 * 1024) {
    std::vector<std::uint8_t> data = in.ConsumeBytes<std::uint8_t>(bytes);
    data.resize(bytes);
    dataset.write(data.data(), type);
  }
}

void replace_attribute(H5::H5File& file, const char* owner_name, const char* name, FuzzedDataProvider& in) {
  if (!file.nameExists(owner_name)) return;
  H5::H5Object* owner = nullptr;
  H5::Group group;
  H5::DataSet dataset;
  if (file.childObjType(owner_name) == H5O_TYPE_GROUP) {
    group = file.openGroup(owner_name);
    owner = &group;
  } else {
    dataset = file.openDataSet(owner_name);
    owner = &dataset;
  }
  if (owner->attrExists(name)) owner->removeAttr(name);
  H5::DataType type = pick_type(in);
  if (type.getClass() == H5T_STRING) return;  // removed: a reader must miss it
  const hsize_t points = in.ConsumeIntegralInRange<hsize_t>(0, 3);
  const H5::DataSpace space = points == 1 && in.ConsumeBool() ? H5::DataSpace(H5S_SCALAR) : H5::DataSpace(1, &points);
  H5::Attribute attribute = owner->createAttribute(name, type, space);
  std::vector<std::uint8_t> data = in.ConsumeBytes<std::uint8_t>(points * type.getSize());
  data.resize(points * type.getSize());
  if (!data.empty()) attribute.write(type, data.data());
}

void edit(const std::string& path, FuzzedDataProvider& in) {
  H5::H5File file(path, H5F_ACC_RDWR);
  const int edits = in.ConsumeIntegralInRange(1, 6);
  for (int e = 0; e < edits && in.remaining_bytes() > 0; ++e) {
    try {
      switch (in.ConsumeIntegralInRange(0, 3)) {
        case 0:
        case 1: replace_dataset(file, in.PickValueInArray(kDatasets), in); break;
        case 2: {
          const char* name = in.PickValueInArray(kObjects);
          if (file.nameExists(name)) file.unlink(name);
          break;
        }
        default: replace_attribute(file, in.PickValueInArray(kObjects), in.PickValueInArray(kAttributes), in); break;
      }
    } catch (const H5::Exception&) {
      // An edit HDF5 refuses (a chunk larger than a fixed extent, ...): the file stays valid.
    }
  }
}

// The base record's bytes, written once: copying them is much faster than writing the record.
const std::vector<char>& base_record() {
  static const std::vector<char> bytes = [] {
    write_base_record(record_path());
    std::ifstream in(record_path(), std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }();
  return bytes;
}

void write_file(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) std::abort();
}

template <class Read>
void refused_or_read(Read&& read) {
  try {
    read();
  } catch (const std::runtime_error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5::Exception::dontPrint();
  // HDF5 keeps freed blocks on its own free lists, without bound by default: over a run of
  // thousands of files that reads as a leak to -rss_limit_mb.
  H5set_free_list_limits(1 << 20, 1 << 18, 1 << 20, 1 << 18, 1 << 20, 1 << 18);
  std::atexit([] { std::remove(record_path().c_str()); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = record_path();
  write_file(path, base_record());
  FuzzedDataProvider in(data, size);
  edit(path, in);
  refused_or_read([&] { (void)kerf::read_recorded_checkpoint(path); });
  refused_or_read([&] { (void)kerf::read_recorded_history(path, 2e-8); });
  refused_or_read([&] { (void)kerf::read_recorded_history(path, 1e300); });
  refused_or_read([&] { (void)kerf::read_recorded_snapshot(path, -1); });
  refused_or_read([&] { (void)kerf::read_recorded_snapshot(path, 0); });
  refused_or_read([&] { (void)kerf::read_recorded_time_series(path, 2); });
  refused_or_read([&] { (void)kerf::read_recorded_time_series(path, 1000); });
  return 0;
}
