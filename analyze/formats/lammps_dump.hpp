// LAMMPS text dumps (dump atom/custom and dump local): read one snapshot at a time, and
// written, with the one convention for the triclinic box bounds (docs/trajectory-format.md).
#pragma once

#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "frame.hpp"

namespace gs::analyze {

/// One snapshot of a LAMMPS text dump: its step, its time (ITEM: TIME, NaN when absent), the box
/// with LAMMPS's bounding-box rules undone, and a table of numbers (rows × columns, the column
/// names as the ITEM: ATOMS or ITEM: ENTRIES line gives them).
struct DumpSnapshot {
  std::int64_t step = 0;
  double time = NAN;
  /// The cell [xlo, xhi) × [ylo, yhi) with tilt xy (0 for an orthogonal box). For a triclinic
  /// box LAMMPS writes xlo_bound = xlo + min(0, xy) and xhi_bound = xhi + max(0, xy) (xz = 0 in
  /// 2D); these are undone.
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0, xy = 0;
  bool triclinic = false;
  std::vector<std::string> columns;
  std::vector<double> values;
  std::size_t rows = 0;

  /// The index of a column, or -1.
  int column(std::string_view name) const;
  double at(std::size_t row, int column) const { return values[row * columns.size() + column]; }
};

/// Reads a dump of per-atom rows ("ATOMS") or of local rows ("ENTRIES") snapshot by snapshot,
/// plain or gzip-compressed (LAMMPS's dump custom/gz; zlib reads both). Anything malformed is an
/// InputError naming the file, the snapshot (index and step), the line and the value; a dump
/// that ends inside a snapshot is one too.
class LammpsDumpReader {
 public:
  /// `rows` is "ATOMS" or "ENTRIES": the item that counts and heads the rows.
  LammpsDumpReader(const std::string& path, std::string rows);
  /// The next snapshot into `out`; false at the end of the file.
  bool next(DumpSnapshot& out);
  const std::string& path() const { return m_path; }
  /// Snapshots read so far.
  long count() const { return m_count; }
  /// "FILE: snapshot K (step S)" for messages about the last snapshot read.
  std::string where(const DumpSnapshot& s) const;

 private:
  bool line(std::string& out);
  /// The line after an ITEM: header, split (into `text`, which the words view).
  std::vector<std::string_view> value_line(const char* item, std::string& text);
  /// The three bound lines after an ITEM: BOX BOUNDS header, LAMMPS's bounding box undone.
  void read_box(const std::string& header, DumpSnapshot& out);
  /// The column names of an ITEM: ATOMS/ENTRIES header and its `rows` rows.
  void read_rows(const std::string& header, std::size_t rows, DumpSnapshot& out);
  [[noreturn]] void fail(const std::string& what) const;
  struct Close {
    void operator()(gzFile f) const { gzclose(f); }
  };
  std::string m_path, m_rows;
  std::unique_ptr<gzFile_s, Close> m_in;
  std::string m_buffer;
  std::string m_pending;  ///< a line read ahead (the ITEM that starts the next snapshot)
  bool m_has_pending = false;
  long m_line = 0, m_count = 0;
  std::int64_t m_step = -1;
};

/// One frame as a LAMMPS dump custom snapshot (read_dump, OVITO): ids from 1 (LAMMPS refuses
/// id 0), positions inside the parallelogram cell, the box as LAMMPS's triclinic bounds (the
/// rule that LammpsDumpReader undoes), ITEM: TIME first unless `time` is false (readers that
/// want the 9-line header: MDAnalysis 2.4), the local solid fraction when tessellated.
void write_lammps(std::ostream& out, const Frame& frame, bool time);

/// The frame's contacts as a LAMMPS dump local snapshot (index id1 id2 fn ft overlap), grain
/// ids as in write_lammps.
void write_lammps_contacts(std::ostream& out, const Frame& frame, bool time);

}  // namespace gs::analyze
