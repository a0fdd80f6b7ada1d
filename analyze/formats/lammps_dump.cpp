#include "lammps_dump.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>

#include "error.hpp"

namespace gs::analyze {

namespace {

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/// The next blank-separated token of `rest` (empty at its end), which moves past it.
std::string_view next_token(std::string_view& rest) {
  std::size_t k = 0;
  while (k < rest.size() && blank(rest[k])) ++k;
  const std::size_t start = k;
  while (k < rest.size() && !blank(rest[k])) ++k;
  const std::string_view token = rest.substr(start, k - start);
  rest.remove_prefix(k);
  return token;
}

std::vector<std::string_view> split(std::string_view text) {
  std::vector<std::string_view> out;
  for (std::string_view token = next_token(text); !token.empty(); token = next_token(text)) out.push_back(token);
  return out;
}

/// Parses the whole token as a number; false if any of it is not.
template <typename T>
bool number(std::string_view token, T& out) {
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, out);
  return ec == std::errc() && ptr == end;
}

bool starts_with(std::string_view text, std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; }

}  // namespace

int DumpSnapshot::column(std::string_view name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

LammpsDumpReader::LammpsDumpReader(const std::string& path, std::string rows)
    : m_path(path), m_rows(std::move(rows)), m_in(gzopen(path.c_str(), "rb")) {
  if (!m_in) throw InputError("cannot open " + path + ": " + std::strerror(errno));
  gzbuffer(m_in.get(), 1 << 17);
  m_buffer.resize(1 << 12);
}

bool LammpsDumpReader::line(std::string& out) {
  if (m_has_pending) {
    out = std::move(m_pending);
    m_has_pending = false;
    return true;
  }
  // A line longer than the buffer comes in pieces; a NUL byte ends a piece early (not text).
  out.clear();
  ++m_line;  // the line being read, for messages
  for (;;) {
    if (!gzgets(m_in.get(), m_buffer.data(), static_cast<int>(m_buffer.size()))) {
      int code = 0;
      const char* message = gzerror(m_in.get(), &code);
      if (code == Z_BUF_ERROR) fail("the compressed file is truncated (" + std::string(message) + ")");
      if (code != Z_OK) fail(std::string("read error: ") + message);
      if (out.empty()) {
        --m_line;
        return false;
      }
      break;
    }
    const std::size_t n = std::strlen(m_buffer.data());
    out.append(m_buffer.data(), n);
    if (n > 0 && m_buffer[n - 1] == '\n') {
      out.pop_back();
      break;
    }
    if (n + 1 < m_buffer.size() && !gzeof(m_in.get())) fail("a NUL byte: not a text dump");
    if (out.size() > (std::size_t(1) << 24)) fail("a line longer than 16 MB: not a text dump");
  }
  if (!out.empty() && out.back() == '\r') out.pop_back();
  return true;
}

void LammpsDumpReader::fail(const std::string& what) const {
  throw InputError(m_path + ": snapshot " + std::to_string(m_count) +
                   (m_step >= 0 ? " (step " + std::to_string(m_step) + ")" : std::string()) + ", line " +
                   std::to_string(m_line) + ": " + what);
}

std::string LammpsDumpReader::where(const DumpSnapshot& s) const {
  return m_path + ": snapshot " + std::to_string(m_count - 1) + " (step " + std::to_string(s.step) + ")";
}

bool LammpsDumpReader::next(DumpSnapshot& out) {
  std::string text;
  do {
    if (!line(text)) return false;
  } while (split(text).empty());
  const std::int64_t previous_step = m_step;
  m_step = -1;
  out = DumpSnapshot{};
  bool have_step = false, have_box = false, have_time = false, have_units = false, have_count = false;
  long long count = -1;
  const std::string rows_item = "ITEM: " + m_rows;
  const std::string count_item = "ITEM: NUMBER OF " + m_rows;
  // An item twice in one snapshot is a snapshot cut short before its rows (its values would
  // otherwise be taken over by the next snapshot's).
  auto once = [&](bool& seen, const std::string& item) {
    if (seen) fail(item + " again before " + rows_item + ": the snapshot ends before its rows");
    seen = true;
  };
  for (;;) {
    if (!starts_with(text, "ITEM:")) fail("expected an ITEM: line; got '" + text.substr(0, 60) + "'");
    if (text == "ITEM: TIMESTEP") {
      once(have_step, text);
      const auto v = value_line("TIMESTEP", text);
      if (v.size() != 1 || !number(v[0], out.step) || out.step < 0)
        fail("ITEM: TIMESTEP is not a non-negative integer: '" + text + "'");
      if (out.step <= previous_step)
        fail("step " + std::to_string(out.step) + " follows step " + std::to_string(previous_step) +
             ": steps must increase");
      m_step = out.step;
    } else if (text == "ITEM: TIME") {
      once(have_time, text);
      const auto v = value_line("TIME", text);
      if (v.size() != 1 || !number(v[0], out.time) || !std::isfinite(out.time))
        fail("ITEM: TIME is not a finite number: '" + text + "'");
    } else if (text == "ITEM: UNITS") {
      once(have_units, text);
      value_line("UNITS", text);
    } else if (text == count_item) {
      once(have_count, text);
      const auto v = value_line(count_item.c_str() + 6, text);
      if (v.size() != 1 || !number(v[0], count) || count < 0)
        fail(count_item + " is not a non-negative integer: '" + text + "'");
    } else if (starts_with(text, "ITEM: BOX BOUNDS")) {
      once(have_box, "ITEM: BOX BOUNDS");
      read_box(text, out);
    } else if (starts_with(text, rows_item + " ") || text == rows_item) {
      if (!have_step) fail(rows_item + " before ITEM: TIMESTEP");
      if (count < 0) fail(rows_item + " before " + count_item);
      if (!have_box) fail(rows_item + " before ITEM: BOX BOUNDS");
      read_rows(text, static_cast<std::size_t>(count), out);
      ++m_count;
      return true;
    } else if (starts_with(text, "ITEM: ATOMS") || starts_with(text, "ITEM: ENTRIES") ||
               starts_with(text, "ITEM: NUMBER OF ")) {
      const bool atoms = text.find("ATOMS") != std::string::npos;
      fail("'" + text.substr(0, 40) + "': this file holds " +
           (atoms ? "per-atom rows (a dump atom or custom)" : "local rows (a dump local)") + ", not " +
           (m_rows == "ATOMS" ? "atoms" : "local entries"));
    } else {
      fail("unknown item '" + text.substr(0, 60) + "'");
    }
    if (!line(text)) fail("the file ends before " + rows_item);
  }
}

std::vector<std::string_view> LammpsDumpReader::value_line(const char* item, std::string& text) {
  if (!line(text)) fail(std::string("the file ends after ITEM: ") + item);
  return split(text);
}

void LammpsDumpReader::read_box(const std::string& header, DumpSnapshot& out) {
  std::string text = header;
  const auto words = split(std::string_view(text).substr(16));
  out.triclinic = !words.empty() && words[0] == "xy";
  const std::size_t flags = out.triclinic ? 3 : 0;
  if (!words.empty() && (words[0] == "abc" || words[0] == "origin"))
    fail("a general triclinic box (ITEM: BOX BOUNDS abc origin) is not a Lees-Edwards cell; "
         "dump with a restricted triclinic box");
  if (words.size() != flags + 3 || (out.triclinic && (words[1] != "xz" || words[2] != "yz")))
    fail("unreadable ITEM: BOX BOUNDS '" + text + "'");
  for (int axis = 0; axis < 2; ++axis)
    if (words[flags + axis] != "pp")
      fail(std::string("the box is not periodic in ") + "xy"[axis] + " (boundary '" +
           std::string(words[flags + axis]) + "'): not a bi-periodic shear cell");
  double bound[3][3] = {};
  for (int axis = 0; axis < 3; ++axis) {
    const auto v = value_line("BOX BOUNDS", text);
    const std::size_t want = out.triclinic ? 3 : 2;
    if (v.size() != want) fail("a box bound line has " + std::to_string(v.size()) + " numbers, not " +
                               std::to_string(want) + ": '" + text + "'");
    for (std::size_t c = 0; c < want; ++c)
      if (!number(v[c], bound[axis][c]) || !std::isfinite(bound[axis][c]))
        fail("box bound '" + std::string(v[c]) + "' is not a finite number");
  }
  out.xy = out.triclinic ? bound[0][2] : 0.0;
  if (out.triclinic && (bound[1][2] != 0.0 || bound[2][2] != 0.0))
    fail("the box has an xz or yz tilt: not a 2D cell sheared along x");
  out.xlo = bound[0][0] - std::min(0.0, out.xy);
  out.xhi = bound[0][1] - std::max(0.0, out.xy);
  out.ylo = bound[1][0];
  out.yhi = bound[1][1];
  if (!(out.xhi > out.xlo) || !(out.yhi > out.ylo))
    fail("the box is empty: x in [" + show(out.xlo) + ", " + show(out.xhi) + "), y in [" + show(out.ylo) +
         ", " + show(out.yhi) + ")");
}

void LammpsDumpReader::read_rows(const std::string& header, std::size_t rows, DumpSnapshot& out) {
  std::string text = header;
  for (const auto name : split(std::string_view(text).substr(6 + m_rows.size())))
    out.columns.emplace_back(name);
  if (out.columns.empty()) fail("ITEM: " + m_rows + " names no columns");
  const std::size_t width = out.columns.size();
  out.rows = rows;
  // The count is the file's claim: memory grows with the rows actually read (a claim of 10^12
  // rows in a short file is then "the file ends after ... rows", not out of memory).
  out.values.clear();
  for (std::size_t r = 0; r < out.rows; ++r) {
    if (!line(text))
      fail("the file ends after " + std::to_string(r) + " of " + std::to_string(rows) + " rows");
    out.values.resize((r + 1) * width);
    // Parsed in place, token by token: a row is the hot path of a large dump.
    std::string_view rest(text);
    for (std::size_t c = 0; c < width; ++c) {
      const std::string_view token = next_token(rest);
      if (token.empty() || (c + 1 == width && !next_token(rest).empty()))
        fail("row " + std::to_string(r) + " has " + std::to_string(split(text).size()) + " values for " +
             std::to_string(width) + " columns");
      if (!number(token, out.values[r * width + c]))
        fail("row " + std::to_string(r) + ", column " + out.columns[c] + ": '" + std::string(token) +
             "' is not a number");
    }
  }
}

// Writing

namespace {

/// LAMMPS's triclinic bounds: xlo_bound = xlo + min(0, xy), xhi_bound = xhi + max(0, xy)
/// (docs/trajectory-format.md, "Exports").
void lammps_box(std::ostream& out, const Box& box) {
  const double xy = box.offset();
  out << "ITEM: BOX BOUNDS xy xz yz pp pp pp\n"
      << std::min(0.0, xy) << " " << box.length() + std::max(0.0, xy) << " " << xy << "\n"
      << 0.0 << " " << box.height() << " 0\n"
      << "-0.5 0.5 0\n";
}

/// LAMMPS writes ITEM: TIME first (dump_modify time yes); readers that expect the 9-line header
/// of a dump without it (MDAnalysis 2.4) want `time` false.
void lammps_header(std::ostream& out, const Frame& frame, const char* count, std::size_t n, bool time) {
  if (time) out << "ITEM: TIME\n" << frame.time << "\n";
  out << "ITEM: TIMESTEP\n" << frame.step << "\nITEM: NUMBER OF " << count << "\n" << n << "\n";
  lammps_box(out, frame.box);
}

}  // namespace

/// One frame as a LAMMPS dump custom snapshot: ids from 1 (LAMMPS refuses id 0), the local
/// solid fraction when the frame was tessellated.
void write_lammps(std::ostream& out, const Frame& frame, bool time) {
  const bool nu = !frame.local_solid_fraction.empty(), images = !frame.image.empty();
  lammps_header(out, frame, "ATOMS", frame.size(), time);
  out << "ITEM: ATOMS id type x y z vx vy vz radius mass omegaz" << (nu ? " local_solid_fraction" : "")
      << (images ? " ix iy xu yu\n" : "\n");
  for (std::size_t k = 0; k < frame.size(); ++k) {
    const Vec2 r = frame.box.in_parallelogram(frame.position[k]);
    out << frame.id[k] + 1 << " 1 " << r.x << " " << r.y << " 0 " << frame.velocity[k].x << " "
        << frame.velocity[k].y << " 0 " << frame.radius[k] << " " << frame.mass[k] << " "
        << frame.angular_velocity[k];
    if (nu) out << " " << frame.local_solid_fraction[k];
    if (images) {
      // The counts of the parallelogram's image of the centre: the same unwrapped centre.
      const ImageShift moved = frame.box.shift_between(frame.position[k], r);
      const Vec2 u = frame.unwrapped(k);
      out << " " << frame.image[k].x - moved.col << " " << frame.image[k].y - moved.row << " " << u.x << " " << u.y;
    }
    out << "\n";
  }
}

/// The contacts as a LAMMPS dump local snapshot, grain ids as in write_lammps.
void write_lammps_contacts(std::ostream& out, const Frame& frame, bool time) {
  const ContactList& c = frame.contacts;
  lammps_header(out, frame, "ENTRIES", c.size(), time);
  out << "ITEM: ENTRIES index id1 id2 fn ft overlap\n";
  for (std::size_t k = 0; k < c.size(); ++k)
    out << k + 1 << " " << frame.id[c.i[k]] + 1 << " " << frame.id[c.j[k]] + 1 << " "
        << c.normal_force[k] << " " << c.tangential_force[k] << " " << c.overlap[k] << "\n";
}

}  // namespace gs::analyze
