// The writer of the HDF5 trajectory archive, laid out as H5MD 1.1 (docs/trajectory-format.md),
// and the schema lookups both sides use.
#include "archive.hpp"

#include <algorithm>
#include <csignal>

#include <cstring>

#include <cerrno>

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "archive_types.hpp"
#include "error.hpp"
#include "version.hpp"
#include "whole_output.hpp"

namespace gs {

namespace schema {
const Dataset& find(std::string_view path) {
  for (const auto& d : datasets)
    if (d.path == path) return d;
  throw std::logic_error("schema has no dataset " + std::string(path));
}

std::string_view h5md_unit(std::string_view units) {
  // clang-format off
  static constexpr std::pair<std::string_view, std::string_view> table[] = {
      {"1", ""}, {"d", "d"}, {"m", "m"}, {"sqrt(m/P)", "t"}, {"sqrt(P/m)", "t-1"}, {"d sqrt(P/m)", "d t-1"},
      {"P", "m t-2"}, {"P d", "d m t-2"}, {"P d^2", "d2 m t-2"}};
  // clang-format on
  for (const auto& [ours, h5md] : table)
    if (ours == units) return h5md;
  throw std::logic_error("no H5MD unit string for units " + std::string(units));
}
}  // namespace schema

namespace {

using schema::Series;
using schema::Type;

std::string parent(std::string_view path) {
  return std::string(path.substr(0, path.rfind('/')));
}

/// Creates every missing group on the way to `path`, top down, so that each gets our group
/// properties (no modification times) instead of the defaults of implicit creation.
void ensure_groups(hid_t file, std::string_view path) {
  std::size_t pos = 0;
  while ((pos = path.find('/', pos + 1)) != std::string_view::npos) {
    const std::string prefix(path.substr(0, pos));
    if (!h5::exists(file, prefix)) h5::create_group(file, prefix);
  }
}

}  // namespace

std::vector<hsize_t> resolve_shape(std::string_view shape, hsize_t frames, hsize_t grains,
                                   hsize_t samples, hsize_t contacts) {
  std::vector<hsize_t> dims;
  std::size_t pos = 0;
  while ((pos = shape.find('[', pos)) != std::string_view::npos) {
    const std::size_t end = shape.find(']', pos);
    const std::string_view token = shape.substr(pos + 1, end - pos - 1);
    if (token == "F") dims.push_back(frames);
    else if (token == "F+1") dims.push_back(frames + 1);
    else if (token == "N") dims.push_back(grains);
    else if (token == "O") dims.push_back(samples);
    else if (token == "C") dims.push_back(contacts);
    else dims.push_back(std::stoull(std::string(token)));
    pos = end;
  }
  return dims;
}

// ---------------------------------------------------------------------------------------------

namespace {

/// Removes the temporaries of earlier writers of `target` whose process is gone (killed during
/// their final write): `.NAME.tmpPID` beside it, PID no longer running.
void remove_stale_temporaries(const std::filesystem::path& target) {
  const auto directory = target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
  const std::string prefix = "." + target.filename().string() + ".tmp";
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) continue;
    if (::kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH)
      std::filesystem::remove(entry.path(), error);
  }
}

}  // namespace

std::string ArchiveWriter::resolve_target(const std::string& path) {
  // The archive is renamed over its name at the end, which replaces whatever is there: a
  // symlink is followed (the archive goes where it points, the link stays), and a name that
  // is not a regular file (a device, a FIFO, a directory) is refused before anything is made.
  const OutputTarget target = output_target(path);
  if (const std::string owner = target.kind.empty() ? run_file_kind(target.path) : ""; !owner.empty())
    throw InputError(path + " is " + owner + ": writing it would lose that run; give another name");
  if (!target.kind.empty())
    throw InputError(path + " is " + target.kind +
                     ": an archive is written under a temporary name and renamed over its own, which "
                     "would replace it; give a file name (or write a stream, -o NAME.gs or -)");
  return target.path;
}

ArchiveWriter::ArchiveWriter(const std::string& path, const Parameters& parameters,
                             ArchiveLayout layout)
    : m_path(path), m_layout(layout) {
  auto target = std::filesystem::path(resolve_target(path));
  if (target.string() != path) m_rename_to = target.string();
  remove_stale_temporaries(target);
  m_temp = (target.parent_path() / ("." + target.filename().string() + ".tmp" +
                                    std::to_string(::getpid())))
               .string();
  m_file = h5::create_file(m_temp);
  const hid_t f = m_file.get();
  {
    auto h5md = h5::create_group(f, "/h5md");
    h5::write_int_attribute(h5md.get(), "version", {h5md_major_version, h5md_minor_version});
    auto author = h5::create_group(f, "/h5md/author");
    const auto user = parameters.find("author");
    h5::write_string_attribute(author.get(), "name",
                               user != parameters.end() ? user->second : "granshear user");
    auto creator = h5::create_group(f, "/h5md/creator");
    h5::write_string_attribute(creator.get(), "name", "granshear");
    h5::write_string_attribute(creator.get(), "version", granshear_version);
    // H5MD 1.1's units module: every dimensional dataset carries a `unit` in this system.
    auto modules = h5::create_group(f, "/h5md/modules");
    auto units = h5::create_group(f, "/h5md/modules/units");
    h5::write_int_attribute(units.get(), "version", {1, 0});
    h5::write_string_attribute(units.get(), "system", std::string(schema::unit_system));
  }
  auto group = h5::create_group(f, "/parameters");
  for (const auto& [key, value] : parameters) h5::write_string_attribute(group.get(), key, value);
}

ArchiveWriter::~ArchiveWriter() {
  if (m_file) {
    m_sets.clear();
    m_file.reset();
    std::remove(m_temp.c_str());
  }
}

void ArchiveWriter::create_series(Series series) {
  const hid_t f = m_file.get();
  for (const auto& d : schema::datasets) {
    // Contact rows are created with the frames they belong to; fixed data is written apart.
    const bool wanted = series == Series::observable
                            ? d.series == Series::observable
                            : d.series == Series::frame || d.series == Series::contact;
    if (!wanted || (d.optional && !carries(d.path))) continue;
    const std::string path(d.path);
    auto dims = resolve_shape(d.shape, 0, m_fixed.radius.size(), 0, 0);
    dims[0] = 0;
    Extendible set;
    set.inner.assign(dims.begin() + 1, dims.end());
    set.type = d.type;
    set.row_bytes = H5Tget_size(file_type(d.type));
    for (hsize_t c : set.inner) set.row_bytes *= c;
    // A series of scalars (at most four numbers a row) waits for a chunk's worth of rows.
    set.buffered = set.row_bytes <= 32 && d.series != Series::contact;
    std::vector<hsize_t> max_dims = dims, chunk = dims;
    max_dims[0] = H5S_UNLIMITED;
    // A chunk per frame for per-grain data (a frame is read whole, a series frame by frame);
    // contact rows and scalar series in blocks of many rows.
    chunk[0] = d.series == Series::contact       ? m_layout.contact_rows
               : d.series == Series::observable ? m_layout.observable_rows
               : set.inner.empty()              ? m_layout.observable_rows
                                                : 1;
    for (auto& c : chunk) c = std::max<hsize_t>(c, 1);
    h5::Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()),
                     H5Sclose, path + ": cannot create dataspace");
    h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "cannot create dataset properties");
    h5::check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()),
              path + ": cannot set chunks");
    if (m_layout.compress) {
      h5::check(H5Pset_shuffle(dcpl.get()), path + ": cannot set shuffle");
      h5::check(H5Pset_deflate(dcpl.get(), 1), path + ": cannot set deflate");
    }
    // A checksum of every chunk: a flipped byte is a read error, not a wrong number.
    h5::check(H5Pset_fletcher32(dcpl.get()), path + ": cannot set the checksum");
    // No modification times: the same content gives the same bytes (resumed runs compare so).
    h5::check(H5Pset_obj_track_times(dcpl.get(), 0), path + ": cannot disable times");
    h5::Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "cannot create link properties");
    h5::check(H5Pset_create_intermediate_group(lcpl.get(), 1), "cannot set intermediate groups");
    ensure_groups(f, path);
    set.dataset = h5::Handle(H5Dcreate2(f, path.c_str(), file_type(d.type), space.get(),
                                        lcpl.get(), dcpl.get(), H5P_DEFAULT),
                             H5Dclose, m_temp + ": cannot create dataset " + path);
    if (const auto unit = schema::h5md_unit(d.units); !unit.empty())
      h5::write_string_attribute(set.dataset.get(), "unit", std::string(unit));
    m_sets.emplace(d.path, std::move(set));
  }
  // H5MD: every element of a series shares the clock's step and time through hard links.
  const std::string clock(series == Series::frame ? schema::frame_clock : schema::observable_clock);
  for (const auto& d : schema::datasets) {
    if (d.series != series || !d.path.ends_with("/value") || (d.optional && !carries(d.path))) continue;
    const std::string group = parent(d.path);
    if (group == clock) continue;
    for (const char* leaf : {"/step", "/time"})
      h5::check(H5Lcreate_hard(f, (clock + leaf).c_str(), f, (group + leaf).c_str(), H5P_DEFAULT,
                               H5P_DEFAULT),
                m_temp + ": cannot link " + group + leaf);
  }
}

void ArchiveWriter::append(std::string_view path, const void* data, hsize_t rows) {
  Extendible& set = m_sets.at(path);
  if (rows == 0) return;
  if (set.buffered) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    set.pending.insert(set.pending.end(), bytes, bytes + rows * set.row_bytes);
    if (set.pending.size() >= m_layout.observable_rows * set.row_bytes) {
      write_rows(set, path, set.pending.data(), set.pending.size() / set.row_bytes);
      set.pending.clear();
    }
    return;
  }
  write_rows(set, path, data, rows);
}

void ArchiveWriter::write_pending() {
  for (auto& [path, set] : m_sets)
    if (!set.pending.empty()) {
      write_rows(set, path, set.pending.data(), set.pending.size() / set.row_bytes);
      set.pending.clear();
    }
}

void ArchiveWriter::write_rows(Extendible& set, std::string_view path, const void* data, hsize_t rows) {
  std::vector<hsize_t> dims{set.rows + rows};
  dims.insert(dims.end(), set.inner.begin(), set.inner.end());
  const std::string where = m_temp + ": dataset " + std::string(path);
  h5::check(H5Dset_extent(set.dataset.get(), dims.data()), where + ": cannot extend");
  const auto selection = h5::select_rows(set.dataset.get(), set.rows, rows, where);
  h5::check(H5Dwrite(set.dataset.get(), memory_type(set.type), selection.memory_space.get(),
                     selection.file_space.get(), H5P_DEFAULT, data),
            where + ": write failed");
  set.rows += rows;
}

bool ArchiveWriter::carries(std::string_view dataset) const {
  return std::find(m_optional.begin(), m_optional.end(), dataset) != m_optional.end();
}

void ArchiveWriter::write(const Frame& frame) {
  if (!m_file) throw InputError("write to closed archive " + m_path);
  const hid_t f = m_file.get();
  if (!m_has_frames) {
    for (const FrameArray& a : frame_arrays)
      if (a.fixed) visit_arrays(m_fixed, frame, a, [](auto& kept, const auto& given) { kept = given; });
    for (const FrameArray& a : frame_arrays)
      if (a.optional && !visit_array(frame, a, [](const auto& v) { return v.empty(); }))
        m_optional.push_back(a.dataset);
    create_series(Series::frame);
    for (const FrameArray& a : frame_arrays) {
      if (!a.fixed) continue;
      const schema::Dataset& d = schema::find(a.dataset);
      const hsize_t n = frame.size();
      const std::string path(d.path);
      h5::Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, path + ": no dataspace");
      h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "cannot create dataset properties");
      h5::check(H5Pset_obj_track_times(dcpl.get(), 0), path + ": cannot disable times");
      if (n > 0) {  // one chunk, for its checksum
        h5::check(H5Pset_chunk(dcpl.get(), 1, &n), path + ": cannot set chunks");
        h5::check(H5Pset_fletcher32(dcpl.get()), path + ": cannot set the checksum");
      }
      h5::Handle set(H5Dcreate2(f, path.c_str(), file_type(d.type), space.get(), H5P_DEFAULT,
                                dcpl.get(), H5P_DEFAULT),
                     H5Dclose, m_temp + ": cannot create dataset " + path);
      if (const auto unit = schema::h5md_unit(d.units); !unit.empty())
        h5::write_string_attribute(set.get(), "unit", std::string(unit));
      const void* data = visit_array(m_fixed, a, [](const auto& v) { return static_cast<const void*>(v.data()); });
      if (n > 0)
        h5::check(H5Dwrite(set.get(), memory_type(d.type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
                  m_temp + ": cannot write " + path);
    }
    {
      auto box = h5::open_group(f, std::string(schema::particles) + "/box");
      h5::write_int_scalar_attribute(box.get(), "dimension", 2);  // H5MD: Integer[], a scalar
      h5::write_string_array_attribute(box.get(), "boundary", {"periodic", "periodic"});
    }
    const std::int64_t zero = 0;
    append("/contacts/offset", &zero, 1);
    m_has_frames = true;
  } else {
    for (const FrameArray& a : frame_arrays) {
      if (!a.optional) continue;
      const bool has = !visit_array(frame, a, [](const auto& v) { return v.empty(); });
      if (has != carries(a.dataset))
        throw InputError(m_path + ": frame at step " + std::to_string(frame.step) + (has ? " has " : " lacks ") +
                         std::string(a.dataset) + (has ? ", which the first frame lacks" : ", which the first frame has"));
    }
    for (const FrameArray& a : frame_arrays)
      if (a.fixed && !visit_arrays(m_fixed, frame, a, [](const auto& kept, const auto& given) { return kept == given; }))
        throw InputError(m_path + ": frame at step " + std::to_string(frame.step) +
                         " changes grain radii, masses or ids, which the archive stores once");
  }
  const double edges[4] = {frame.box.length(), 0.0, frame.box.offset(), frame.box.height()};
  const double offset = frame.box.offset();
  append("/particles/disks/position/step", &frame.step, 1);
  append("/particles/disks/position/time", &frame.time, 1);
  append("/particles/disks/box/edges/value", edges, 1);
  append("/particles/disks/box/lees_edwards_offset/value", &offset, 1);
  append("/particles/disks/box/strain/value", &frame.strain, 1);
  // The arrays, walking frame_arrays: a grain's array is one row of its series, a contact's
  // one row per contact; /contacts/pair holds the columns i and j side by side.
  const ContactList& c = frame.contacts;
  std::vector<std::uint32_t> pairs(2 * c.size());
  for (const FrameArray& a : frame_arrays) {
    if (a.fixed || (a.optional && !carries(a.dataset))) continue;
    visit_array(frame, a, [&](const auto& v) {
      if constexpr (std::is_same_v<typename std::decay_t<decltype(v)>::value_type, std::uint32_t>) {
        if (a.column >= 0) {
          for (std::size_t k = 0; k < v.size(); ++k) pairs[2 * k + a.column] = v[k];
          if (a.column == 1) append(a.dataset, pairs.data(), c.size());
          return;
        }
      }
      append(a.dataset, v.data(), a.per_contact() ? c.size() : 1);
    });
  }
  m_contact_rows += static_cast<std::int64_t>(c.size());
  append("/contacts/offset", &m_contact_rows, 1);
}

void ArchiveWriter::write(const Observables& o) {
  if (!m_file) throw InputError("write to closed archive " + m_path);
  if (!m_has_observables) {
    create_series(Series::observable);
    m_has_observables = true;
  }
  append("/observables/pressure/step", &o.step, 1);
  append("/observables/pressure/time", &o.time, 1);
  append("/observables/pressure/value", &o.pressure, 1);
  append("/observables/stress/value", o.stress, 1);
  append("/observables/solid_fraction/value", &o.solid_fraction, 1);
  append("/observables/height/value", &o.height, 1);
  append("/observables/strain/value", &o.strain, 1);
  append("/observables/coordination/value", &o.coordination, 1);
  append("/observables/kinetic_energy/value", &o.kinetic_energy, 1);
}

void ArchiveWriter::note_incomplete(const std::string& problem) {
  if (!m_file) throw InputError(m_path + ": already closed");
  auto h5md = h5::open_group(m_file.get(), "/h5md");
  if (H5Aexists(h5md.get(), "incomplete") > 0) return;  // the first problem stands
  h5::write_string_attribute(h5md.get(), "incomplete", problem);
}

void ArchiveWriter::close() {
  if (!m_file) return;
  try {
    write_pending();
  } catch (...) {
    m_sets.clear();
    m_file.reset();
    std::remove(m_temp.c_str());
    throw;
  }
  errno = 0;
  m_sets.clear();
  const herr_t flushed = H5Fflush(m_file.get(), H5F_SCOPE_GLOBAL);
  const int write_error = errno;
  if (flushed < 0 || write_error == ENOSPC || write_error == EFBIG || write_error == EIO ||
      write_error == EDQUOT) {
    m_file.reset();
    std::remove(m_temp.c_str());
    throw InputError("cannot write " + m_path + " (via " + m_temp + "): " +
                     (write_error ? std::strerror(write_error) : "HDF5 flush failed"));
  }
  const herr_t closed = H5Fclose(m_file.get());
  m_file = h5::Handle();  // closed above, or left to the library: no second close
  if (closed < 0) {
    std::remove(m_temp.c_str());
    throw InputError("cannot write " + m_path + " (via " + m_temp + "): " +
                     (errno ? std::strerror(errno) : "HDF5 close failed"));
  }
  std::error_code error;
  std::filesystem::rename(m_temp, m_rename_to.empty() ? m_path : m_rename_to, error);
  if (error) {
    std::remove(m_temp.c_str());
    throw InputError("cannot rename " + m_temp + " to " + m_path + ": " + error.message());
  }
}

}  // namespace gs
