// The HDF5 trajectory archive, laid out as H5MD 1.1 (docs/trajectory-format.md).
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "h5.hpp"
#include "schema.hpp"
#include "trajectory.hpp"

namespace gs {

inline constexpr int h5md_major_version = 1;
inline constexpr int h5md_minor_version = 1;

/// Resolves a symbolic schema shape such as "[F][N][2]" to numbers.
std::vector<hsize_t> resolve_shape(std::string_view shape, hsize_t frames, hsize_t grains,
                                   hsize_t samples, hsize_t contacts);

/// How an archive's series are stored (docs/trajectory-format.md, "Chunks and filters"; the
/// figures behind the defaults are in docs/performance.md, "Archive input and output").
struct ArchiveLayout {
  /// Rows of /contacts/* per chunk: many contacts per chunk, so that a frame's contacts are a
  /// few chunks (one chunk per contact made /contacts/pair larger than its data).
  hsize_t contact_rows = 16384;
  /// Samples of /observables/* per chunk.
  hsize_t observable_rows = 1024;
  /// Shuffle + deflate (level 1) on every series. Off by default: it saves a quarter of the
  /// file for a write 15 times and a read 3.6 times slower (16000 grains).
  bool compress = false;
};

/// Writes an archive under a temporary name and renames it into place on close(); a writer
/// destroyed without close() removes its temporary file. Grain radii, masses and ids are
/// time-independent: a frame that changes them is rejected.
class ArchiveWriter final : public TrajectoryWriter {
 public:
  /// The file an archive named `path` is renamed onto: a symlink's target, the name itself
  /// otherwise. Throws InputError, naming the path and what it is, when it exists and is not a
  /// regular file (a device, a FIFO, a directory), which the rename would replace.
  static std::string resolve_target(const std::string& path);
  ArchiveWriter(const std::string& path, const Parameters& parameters, ArchiveLayout layout = {});
  ~ArchiveWriter() override;
  ArchiveWriter(const ArchiveWriter&) = delete;
  ArchiveWriter& operator=(const ArchiveWriter&) = delete;

  void write(const Frame& frame) override;
  void write(const Observables& observables) override;
  using TrajectoryWriter::write;
  void close() override;
  /// Records in the archive (attribute /h5md/incomplete) that its source was damaged, so that
  /// readers report it as incomplete instead of complete.
  void note_incomplete(const std::string& problem) override;

 private:
  struct Extendible {
    h5::Handle dataset;
    std::vector<hsize_t> inner;  ///< dimensions after the leading (growing) one
    hsize_t rows = 0;
    schema::Type type = schema::Type::float64;
    std::size_t row_bytes = 0;
    bool buffered = false;
    /// Rows of a series of scalars (a clock, the box, an observable) not yet written: they
    /// are written a chunk at a time, not one call of HDF5 per row.
    std::vector<unsigned char> pending;
  };
  void create_series(schema::Series series);
  void append(std::string_view path, const void* data, hsize_t rows);
  void write_rows(Extendible& set, std::string_view path, const void* data, hsize_t rows);
  void write_pending();
  std::string m_path;
  std::string m_rename_to;  ///< the target of a symlink given as the name, else empty
  std::string m_temp;
  ArchiveLayout m_layout;
  h5::Handle m_file;
  std::map<std::string_view, Extendible> m_sets;
  Frame m_fixed;  ///< the arrays an archive stores once (FrameArray::fixed), from the first frame
  std::int64_t m_contact_rows = 0;
  bool m_has_frames = false;
  bool m_has_observables = false;
  /// The optional datasets the frames carry (FrameArray::optional), set by the first frame.
  std::vector<std::string_view> m_optional;
  bool carries(std::string_view dataset) const;
};

/// Reads an archive, checking the H5MD version and the shape of every dataset against the
/// schema at open. Frames can also be read at random with read_frame().
class ArchiveReader final : public TrajectoryReader {
 public:
  explicit ArchiveReader(const std::string& path);

  const Parameters& parameters() const override { return m_parameters; }
  std::optional<Record> next() override;
  const std::string& problem() const override { return m_problem; }
  const std::string& source() const override { return m_path; }

  std::size_t frame_count() const { return m_frame_step.size(); }
  std::size_t grain_count() const { return m_grains; }
  Frame read_frame(std::size_t index) const;
  const std::vector<Observables>& observables() const { return m_observables; }
  /// The strain of every frame, read at open.
  const std::vector<double>& frame_strains() const { return m_strain; }

 private:
  /// A dataset opened once, with what the chunk check needs of it.
  struct OpenSet {
    h5::Handle dataset;
    schema::Type type = schema::Type::float64;
    std::size_t rank = 0;
    std::size_t row_values = 1;  ///< numbers in a row (the dimensions after the first)
    hsize_t chunk_rows = 0;   ///< 0: not chunked
    hsize_t chunk_bytes = 0;  ///< raw bytes of a chunk
  };
  void open_set(std::string_view name);
  void read_rows(std::string_view name, hsize_t start, hsize_t count, void* out,
                 const std::string& what) const;

  std::string m_path;
  h5::Handle m_file;
  hsize_t m_file_size = 0;
  std::map<std::string_view, OpenSet> m_sets;
  Parameters m_parameters;
  std::string m_problem;
  std::size_t m_grains = 0;
  std::vector<std::int64_t> m_frame_step;
  std::vector<double> m_frame_time;
  /// The frames' boxes (edges, 4 a frame), offsets and strains, read at open.
  std::vector<double> m_edges, m_box_offset, m_strain;
  std::vector<std::int64_t> m_offset;
  Frame m_fixed;  ///< the arrays stored once (FrameArray::fixed), read at open
  std::vector<Observables> m_observables;
  std::vector<std::string_view> m_optional;  ///< the optional datasets present
  std::size_t m_next_frame = 0;
  std::size_t m_next_observable = 0;
};

}  // namespace gs
