// The reader of the HDF5 trajectory archive (docs/trajectory-format.md).
#include <algorithm>
#include <string>
#include <vector>

#include "archive.hpp"
#include "archive_types.hpp"
#include "error.hpp"

namespace gs {

namespace {

using schema::Series;
using schema::Type;

std::string show_shape(const std::vector<hsize_t>& dims) {
  std::string s;
  for (hsize_t d : dims) s += "[" + std::to_string(d) + "]";
  return s.empty() ? "scalar" : s;
}

}  // namespace

void ArchiveReader::open_set(std::string_view name) {
  const std::string what = m_path + ": " + std::string(name);
  OpenSet set;
  set.dataset = h5::open_dataset(m_file.get(), std::string(name));
  set.type = schema::find(name).type;
  const auto dims = h5::shape(set.dataset.get());
  set.rank = dims.size();
  for (std::size_t k = 1; k < dims.size(); ++k) set.row_values *= dims[k];
  h5::Handle plist(H5Dget_create_plist(set.dataset.get()), H5Pclose, what + ": no creation properties");
  if (H5Pget_layout(plist.get()) == H5D_CHUNKED) {
    const int rank = H5Pget_chunk(plist.get(), 0, nullptr);
    if (rank <= 0) throw InputError(what + ": damaged chunk layout");
    std::vector<hsize_t> chunk(static_cast<std::size_t>(rank));
    H5Pget_chunk(plist.get(), rank, chunk.data());
    h5::Handle type(H5Dget_type(set.dataset.get()), H5Tclose, what + ": no type");
    hsize_t raw = H5Tget_size(type.get());
    for (hsize_t c : chunk) raw *= c;
    if (chunk[0] == 0 || raw == 0) throw InputError(what + ": damaged chunk layout");
    set.chunk_rows = chunk[0];
    set.chunk_bytes = raw;
  }
  m_sets.insert_or_assign(name, std::move(set));
}

/// Reads rows [start, start + count) of a dataset whose other dimensions are read whole. The
/// chunks they lie in are checked first: HDF5 1.10 trusts a chunk's stored size, and a damaged
/// one makes its filters (the checksum, inflate) read past their buffer (found by fuzzing). A
/// stored chunk must be no larger than the file and than its raw bytes allow after deflate, and
/// hold at least its checksum.
void ArchiveReader::read_rows(std::string_view name, hsize_t start, hsize_t count, void* out,
                              const std::string& what) const {
  if (count == 0) return;
  const OpenSet& set = m_sets.at(name);
  const hid_t dataset = set.dataset.get();
  if (set.chunk_rows > 0) {
    const hsize_t most = set.chunk_bytes + set.chunk_bytes / 8 + 1024;  // deflate's worst case
    std::vector<hsize_t> at(set.rank, 0);
    for (hsize_t row = start - start % set.chunk_rows; row < start + count; row += set.chunk_rows) {
      at[0] = row;
      // The stored size by coordinates (a lookup in the chunk index): H5Dget_chunk_info_by_coord,
      // which also gives the address, walks every chunk, and made an archive with a chunk per
      // contact 13 times slower to read. A chunk past the end of the file reads as zeros and
      // fails its checksum.
      hsize_t stored = 0;
      if (H5Dget_chunk_storage_size(dataset, at.data(), &stored) < 0)
        throw InputError(what + ": damaged chunk index");
      if (stored == 0) continue;  // never written: read as fill values
      if (stored < 4 || stored > most || stored > m_file_size)
        throw InputError(what + ": damaged chunk (stored size " + std::to_string(stored) + " bytes)");
    }
  }
  const auto selection = h5::select_rows(dataset, start, count, what);
  h5::check(H5Dread(dataset, memory_type(set.type), selection.memory_space.get(), selection.file_space.get(),
                    H5P_DEFAULT, out),
            what + ": cannot be read (damaged data: its checksum or its compression fails)");
}

ArchiveReader::ArchiveReader(const std::string& path) : m_path(path) {
  m_file = h5::open_file(path);
  const hid_t f = m_file.get();
  H5Fget_filesize(f, &m_file_size);
  if (!h5::exists(f, "/h5md")) throw InputError(path + ": not an H5MD file (no /h5md group)");
  {
    auto h5md = h5::open_group(f, "/h5md");
    std::vector<int> version;
    try {
      version = h5::read_int_attribute(h5md.get(), "version");
    } catch (const InputError&) {
      throw InputError(path + ": /h5md has no version attribute");
    }
    if (version.size() != 2 || version[0] != h5md_major_version)
      throw InputError(path + ": /h5md version " +
                       (version.empty() ? std::string("?") : std::to_string(version[0])) +
                       ".x is not supported (this build reads H5MD " +
                       std::to_string(h5md_major_version) + ".x)");
  }
  if (h5::exists(f, "/parameters")) {
    auto group = h5::open_group(f, "/parameters");
    try {
      for (const auto& name : h5::attribute_names(group.get()))
        m_parameters[name] = h5::read_string_attribute(group.get(), name);
      if (h5::exists(f, "/h5md")) {
        auto h5md = h5::open_group(f, "/h5md");
        if (H5Aexists(h5md.get(), "incomplete") > 0) m_problem = h5::read_string_attribute(h5md.get(), "incomplete");
      }
    } catch (const InputError& e) {
      throw InputError(path + ": /parameters: " + e.what());
    }
  }
  const bool has_frames = h5::exists(f, std::string(schema::frame_clock) + "/value");
  const bool has_observables = h5::exists(f, std::string(schema::observable_clock) + "/value");
  // A group without its clock's values is a damaged archive, not an empty one.
  if (!has_frames && (h5::exists(f, std::string(schema::particles)) || h5::exists(f, "/contacts")))
    throw InputError(path + ": missing dataset " + std::string(schema::frame_clock) + "/value");
  if (!has_observables && h5::exists(f, "/observables"))
    throw InputError(path + ": missing dataset " + std::string(schema::observable_clock) + "/value");
  // The first dimension of a series, with the file and dataset named if it has none.
  auto rows = [&](const std::string& name) {
    const auto dims = h5::shape(h5::open_dataset(f, name).get());
    if (dims.empty()) throw InputError(path + ": dataset " + name + " is a scalar, expected a series");
    return dims[0];
  };
  hsize_t frames = 0, grains = 0, samples = 0, contacts = 0;
  if (has_frames) {
    auto position = h5::open_dataset(f, std::string(schema::frame_clock) + "/value");
    const auto dims = h5::shape(position.get());
    if (dims.size() != 3)
      throw InputError(path + ": dataset " + std::string(schema::frame_clock) +
                       "/value has shape " + show_shape(dims) + ", expected [F][N][2]");
    frames = dims[0];
    grains = dims[1];
    if (h5::exists(f, "/contacts/pair"))
      contacts = rows("/contacts/pair");
  }
  if (has_observables)
    samples = rows(std::string(schema::observable_clock) + "/value");
  for (const auto& d : schema::datasets) {
    const bool present = d.series == Series::observable ? has_observables : has_frames;
    if (!present) continue;
    const std::string name(d.path);
    if (d.optional && !h5::exists(f, name)) continue;
    if (!h5::exists(f, name)) throw InputError(path + ": missing dataset " + name);
    auto set = h5::open_dataset(f, name);
    const auto expected = resolve_shape(d.shape, frames, grains, samples, contacts);
    const auto actual = h5::shape(set.get());
    if (actual != expected)
      throw InputError(path + ": dataset " + name + " has shape " + show_shape(actual) +
                       ", expected " + show_shape(expected) + " " + std::string(d.shape));
    h5::Handle type(H5Dget_type(set.get()), H5Tclose, path + ": " + name + ": no type");
    // The class exactly: a string or compound dataset is no number, and would otherwise fail
    // in the read as if damaged.
    const H5T_class_t found = H5Tget_class(type.get());
    const H5T_class_t wanted = d.type == Type::float64 ? H5T_FLOAT : H5T_INTEGER;
    if (found != wanted) {
      const char* kind = found == H5T_INTEGER  ? "integers"
                         : found == H5T_FLOAT  ? "floating-point numbers"
                         : found == H5T_STRING ? "strings"
                                               : "neither integers nor floating-point numbers";
      throw InputError(path + ": dataset " + name + " holds " + kind + "; it should be of type " +
                       std::string(schema::type_name(d.type)));
    }
    open_set(d.path);
  }
  m_grains = grains;
  for (const FrameArray& a : frame_arrays)
    if (a.optional && has_frames && h5::exists(f, std::string(a.dataset))) m_optional.push_back(a.dataset);
  auto read_all = [&](std::string_view name, auto& vector, hsize_t count) {
    vector.resize(count * m_sets.at(name).row_values);
    read_rows(name, 0, count, vector.data(), path + ": " + std::string(name));
  };
  if (has_frames) {
    read_all("/particles/disks/position/step", m_frame_step, frames);
    read_all("/particles/disks/position/time", m_frame_time, frames);
    read_all("/particles/disks/box/edges/value", m_edges, frames);
    read_all("/particles/disks/box/lees_edwards_offset/value", m_box_offset, frames);
    read_all("/particles/disks/box/strain/value", m_strain, frames);
    read_all("/contacts/offset", m_offset, frames + 1);
    for (const FrameArray& a : frame_arrays)
      if (a.fixed) visit_array(m_fixed, a, [&](auto& v) { read_all(a.dataset, v, grains); });
    // The frames' clocks and cells as a run writes them (FrameOrder, check_offset).
    FrameOrder order;
    for (std::size_t k = 0; k < frames; ++k) {
      try {
        order.check(m_frame_step[k], m_frame_time[k], m_strain[k], grains, true);
        check_offset(m_edges[4 * k], m_box_offset[k], m_frame_step[k]);
      } catch (const InputError& e) {
        throw InputError(path + ": frame " + std::to_string(k) + ": " + e.what());
      }
    }
    for (std::size_t k = 0; k < frames; ++k)
      if (!(m_offset[k] <= m_offset[k + 1]) || m_offset[k + 1] > static_cast<std::int64_t>(contacts))
        throw InputError(path + ": dataset /contacts/offset is not non-decreasing within [0, " +
                         std::to_string(contacts) + "] at frame " + std::to_string(k));
  }
  if (has_observables) {
    std::vector<std::int64_t> step;
    std::vector<double> time, pressure, stress, nu, height, strain, z, energy;
    read_all("/observables/pressure/step", step, samples);
    read_all("/observables/pressure/time", time, samples);
    read_all("/observables/pressure/value", pressure, samples);
    read_all("/observables/stress/value", stress, samples);
    read_all("/observables/solid_fraction/value", nu, samples);
    read_all("/observables/height/value", height, samples);
    read_all("/observables/strain/value", strain, samples);
    read_all("/observables/coordination/value", z, samples);
    read_all("/observables/kinetic_energy/value", energy, samples);
    FrameOrder order;
    for (std::size_t k = 0; k < samples; ++k) {
      try {
        order.check(step[k], time[k], strain[k], 0, false);
      } catch (const InputError& e) {
        throw InputError(path + ": observable sample " + std::to_string(k) + ": " + e.what());
      }
    }
    m_observables.resize(samples);
    for (std::size_t k = 0; k < samples; ++k) {
      Observables& o = m_observables[k];
      o.step = step[k];
      o.time = time[k];
      o.strain = strain[k];
      for (int c = 0; c < 4; ++c) o.stress[c] = stress[4 * k + c];
      o.pressure = pressure[k];
      o.solid_fraction = nu[k];
      o.height = height[k];
      o.coordination = z[k];
      o.kinetic_energy = energy[k];
    }
  }
}

Frame ArchiveReader::read_frame(std::size_t index) const {
  if (index >= frame_count())
    throw InputError(m_path + ": frame " + std::to_string(index) + " out of range (" +
                     std::to_string(frame_count()) + " frames)");
  const std::string at = m_path + ": frame " + std::to_string(index) + ": ";
  auto read = [&](std::string_view name, hsize_t start, hsize_t count, void* out) {
    read_rows(name, start, count, out, at + std::string(name));
  };
  Frame frame;
  frame.step = m_frame_step[index];
  frame.time = m_frame_time[index];
  const double* edges = &m_edges[4 * index];
  frame.strain = m_strain[index];
  try {
    frame.box = Box(edges[0], edges[3], m_box_offset[index]);
  } catch (const UsageError& e) {
    throw InputError(at + "/particles/disks/box/edges/value: " + e.what());
  }
  // The arrays, walking frame_arrays: a grain's array is row `index` of its series, a
  // contact's the frame's rows of the contact series; /contacts/pair holds i and j side by side.
  const std::size_t n = m_grains;
  const auto start = static_cast<hsize_t>(m_offset[index]);
  const auto count = static_cast<hsize_t>(m_offset[index + 1] - m_offset[index]);
  std::vector<std::uint32_t> pairs;
  for (const FrameArray& a : frame_arrays) {
    if (a.fixed) {
      visit_arrays(frame, m_fixed, a, [](auto& v, const auto& kept) { v = kept; });
      continue;
    }
    if (a.optional && std::find(m_optional.begin(), m_optional.end(), a.dataset) == m_optional.end()) continue;
    visit_array(frame, a, [&](auto& v) {
      if constexpr (std::is_same_v<typename std::decay_t<decltype(v)>::value_type, std::uint32_t>) {
        if (a.column >= 0) {
          if (pairs.empty() && count > 0) {
            pairs.resize(2 * count);
            read(a.dataset, start, count, pairs.data());
          }
          v.resize(count);
          for (std::size_t k = 0; k < count; ++k) v[k] = pairs[2 * k + a.column];
          return;
        }
      }
      if (a.per_contact()) {
        v.resize(count);
        read(a.dataset, start, count, v.data());
      } else {
        v.resize(n);
        read(a.dataset, index, 1, v.data());
      }
    });
  }
  return frame;
}

std::optional<Record> ArchiveReader::next() {
  const bool frame_left = m_next_frame < frame_count();
  const bool sample_left = m_next_observable < m_observables.size();
  if (frame_left &&
      (!sample_left || m_frame_step[m_next_frame] <= m_observables[m_next_observable].step)) {
    Frame frame = read_frame(m_next_frame);
    try {
      frame.validate();
    } catch (const InputError& e) {
      throw InputError(m_path + ": frame " + std::to_string(m_next_frame) + " (step " +
                       std::to_string(frame.step) + "): " + e.what());
    }
    ++m_next_frame;
    return frame;
  }
  if (sample_left) return m_observables[m_next_observable++];
  return std::nullopt;
}

}  // namespace gs
