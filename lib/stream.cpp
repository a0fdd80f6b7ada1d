#include "stream.hpp"

#include <zlib.h>

#include <sys/stat.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstring>

#include "bytes.hpp"
#include "error.hpp"

static_assert(std::endian::native == std::endian::little,
              "the stream codec writes host doubles as little-endian bytes");

namespace gs {

namespace {

// A frame record: its clock and cell, then its arrays in the order of frame_arrays (frame.hpp),
// each count written before the arrays it counts: N before the grains' arrays, C before the
// contacts', and an optional array's own count (0 or N) before it.
void encode(const Frame& f, std::vector<unsigned char>& buffer) {
  buffer.clear();
  ByteWriter out(buffer);
  out.put(f.step);
  out.put(f.time);
  out.put(f.strain);
  out.put(f.box.length());
  out.put(f.box.height());
  out.put(f.box.offset());
  const std::uint64_t n = f.size(), c = f.contacts.size();
  out.put(n);
  bool contacts_counted = false;
  for (const FrameArray& a : frame_arrays) {
    if (a.per_contact() && !contacts_counted) {
      out.put(c);
      contacts_counted = true;
    }
    visit_array(f, a, [&](const auto& v) {
      if (a.optional) out.put(static_cast<std::uint64_t>(v.size()));
      out.put_array(v.data(), v.size());
    });
  }
}

/// A frame record of a stream of minor version `minor`: the arrays added after it are absent.
Frame decode_frame(const std::vector<unsigned char>& buffer, std::uint32_t minor) {
  ByteReader in(buffer, "frame record");
  Frame f;
  f.step = in.get<std::int64_t>();
  f.time = in.get<double>();
  f.strain = in.get<double>();
  const double length = in.get<double>();
  const double height = in.get<double>();
  const double offset = in.get<double>();
  try {
    if (std::isfinite(length)) check_offset(length, offset, f.step);
    f.box = Box(length, height, offset);
  } catch (const UsageError& e) {
    throw InputError(std::string("frame at step ") + std::to_string(f.step) + ": " + e.what());
  }
  const auto n = in.get<std::uint64_t>();
  std::uint64_t c = 0;
  bool contacts_counted = false;
  for (const FrameArray& a : frame_arrays) {
    if (a.since_minor > minor) continue;
    if (a.per_contact() && !contacts_counted) {
      c = in.get<std::uint64_t>();
      contacts_counted = true;
    }
    std::uint64_t count = a.per_contact() ? c : n;
    if (a.optional) {
      count = in.get<std::uint64_t>();
      if (count != 0 && count != n)
        throw InputError(std::string("frame record has an optional array (") + std::string(a.dataset) + ") of " +
                         std::to_string(count) + " rows for " + std::to_string(n) + " grains");
    }
    visit_array(f, a, [&](auto& v) { in.get_vector(v, count); });
  }
  if (!in.finished()) throw InputError("frame record is longer than its fields");
  return f;
}

void encode(const Observables& o, std::vector<unsigned char>& buffer) {
  buffer.clear();
  ByteWriter out(buffer);
  out.put(o.step);
  out.put(o.time);
  out.put(o.strain);
  out.put_array(o.stress, 4);
  out.put(o.pressure);
  out.put(o.solid_fraction);
  out.put(o.height);
  out.put(o.coordination);
  out.put(o.kinetic_energy);
}

Observables decode_observables(const std::vector<unsigned char>& buffer) {
  ByteReader in(buffer, "observables record");
  Observables o;
  o.step = in.get<std::int64_t>();
  o.time = in.get<double>();
  o.strain = in.get<double>();
  in.get_array(o.stress, 4);
  o.pressure = in.get<double>();
  o.solid_fraction = in.get<double>();
  o.height = in.get<double>();
  o.coordination = in.get<double>();
  o.kinetic_energy = in.get<double>();
  if (!in.finished()) throw InputError("observables record is longer than its fields");
  return o;
}

std::string system_error() { return std::strerror(errno); }

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  // zlib's CRC-32 is this one (IEEE 802.3, reflected, inverted in and out) and takes several
  // bytes a step: 3-4 times a byte-wise table (docs/performance.md). It counts in uInt.
  const auto* p = static_cast<const Bytef*>(data);
  unsigned long c = crc;
  while (size > 0) {
    const auto piece = static_cast<uInt>(std::min<std::size_t>(size, 1u << 30));
    c = ::crc32(c, p, piece);
    p += piece;
    size -= piece;
  }
  return static_cast<std::uint32_t>(c);
}

// ---------------------------------------------------------------------------------------------

StreamWriter::StreamWriter(const std::string& path, const Parameters& parameters, Mode mode)
    : m_path(path == "-" ? "stdout" : path) {
  const bool append = mode == Mode::append;
  if (path == "-") {
    m_file = stdout;
  } else {
    if (mode == Mode::whole) m_whole = std::make_unique<WholeOutput>(path);
    const std::string& open = m_whole ? m_whole->write_path() : path;
    m_file = std::fopen(open.c_str(), append ? "ab" : "wb");
    if (!m_file) throw InputError("cannot open " + path + " for writing: " + system_error());
  }
  try {
    start(path, parameters, append);
  } catch (...) {
    // A constructor that throws runs no destructor: the file is closed here.
    if (m_file != stdout) std::fclose(m_file);
    m_file = nullptr;
    throw;
  }
}

void StreamWriter::start(const std::string& path, const Parameters& parameters, bool append) {
  if (append) {
    m_bytes = static_cast<std::uint64_t>(std::ftell(m_file));
    StreamReader existing(path);
    while (existing.next()) {
    }
    if (existing.minor_version() != stream_minor_version)
      throw InputError(path + ": a stream of minor version " + std::to_string(existing.minor_version()) +
                       ", to which this build (version " + std::to_string(stream_minor_version) +
                       ") cannot append records");
    m_records = existing.record_count();
    return;
  }
  const std::uint32_t version[2] = {stream_major_version, stream_minor_version};
  if (std::fwrite(stream_magic, 1, sizeof stream_magic, m_file) != sizeof stream_magic ||
      std::fwrite(version, sizeof version, 1, m_file) != 1)
    throw InputError("cannot write to " + m_path + ": " + system_error());
  m_bytes = sizeof stream_magic + sizeof version;
  m_buffer.clear();
  ByteWriter out(m_buffer);
  out.put(static_cast<std::uint64_t>(parameters.size()));
  for (const auto& [key, value] : parameters) {
    out.put_string<std::uint32_t>(key);
    out.put_string<std::uint32_t>(value);
  }
  put_record(RecordTag::parameters, m_buffer);
}

StreamWriter::~StreamWriter() {
  if (m_file && m_file != stdout) std::fclose(m_file);
}

void StreamWriter::put_record(RecordTag tag, const std::vector<unsigned char>& payload) {
  if (!m_file) throw InputError("write to closed stream " + m_path);
  unsigned char header[16];
  const auto t = static_cast<std::uint32_t>(tag);
  const std::uint64_t length = payload.size();
  std::memcpy(header, &t, 4);
  std::memcpy(header + 4, &length, 8);
  const std::uint32_t header_crc = crc32(header, 12);
  std::memcpy(header + 12, &header_crc, 4);
  const std::uint32_t payload_crc = crc32(payload.data(), payload.size());
  bool ok = std::fwrite(header, 1, 16, m_file) == 16;
  ok = ok && std::fwrite(payload.data(), 1, payload.size(), m_file) == payload.size();
  ok = ok && std::fwrite(&payload_crc, 4, 1, m_file) == 1;
  ok = ok && std::fflush(m_file) == 0;
  if (!ok) throw InputError("cannot write to " + m_path + ": " + system_error());
  m_bytes += 20 + payload.size();
  ++m_records;
}

void StreamWriter::write(const Frame& frame) {
  encode(frame, m_buffer);
  put_record(RecordTag::frame, m_buffer);
}

void StreamWriter::write(const Observables& observables) {
  encode(observables, m_buffer);
  put_record(RecordTag::observables, m_buffer);
}

std::uint64_t StreamWriter::flush() {
  if (m_file && std::fflush(m_file) != 0) throw InputError("cannot write to " + m_path + ": " + system_error());
  return m_bytes;
}

void StreamWriter::note_incomplete(const std::string& problem) {
  if (m_noted || !m_file) return;  // the first problem stands
  m_buffer.clear();
  ByteWriter(m_buffer).put_string<std::uint32_t>(problem.substr(0, 4096));
  put_record(RecordTag::incomplete, m_buffer);
  m_noted = true;
}

void StreamWriter::close() {
  if (!m_file) return;
  m_buffer.clear();
  ByteWriter out(m_buffer);
  out.put(m_records);
  put_record(RecordTag::end, m_buffer);
  const bool ok = m_file == stdout ? std::fflush(m_file) == 0 : std::fclose(m_file) == 0;
  m_file = nullptr;
  if (!ok) throw InputError("cannot close " + m_path + ": " + system_error());
  if (m_whole) m_whole->commit();
}

// ---------------------------------------------------------------------------------------------

StreamReader::StreamReader(const std::string& path) : m_name(path == "-" ? "stdin" : path) {
  if (path == "-") {
    m_file = stdin;
  } else {
    m_file = std::fopen(path.c_str(), "rb");
    if (!m_file) throw InputError("cannot open " + path + ": " + system_error());
  }
  try {
    read_header();
  } catch (...) {
    // A constructor that throws runs no destructor: the file is closed here.
    if (m_file != stdin) std::fclose(m_file);
    m_file = nullptr;
    throw;
  }
}

void StreamReader::read_header() {
  struct stat info {};
  if (::fstat(fileno(m_file), &info) == 0 && S_ISREG(info.st_mode)) {
    m_size_known = true;
    m_file_size = static_cast<std::uint64_t>(info.st_size);
  }
  char magic[8];
  std::uint32_t version[2];
  if (std::fread(magic, 1, 8, m_file) != 8 || std::memcmp(magic, stream_magic, 8) != 0)
    throw InputError(m_name + ": not a granshear stream (bad or missing magic bytes)");
  if (std::fread(version, sizeof version, 1, m_file) != 1)
    throw InputError(m_name + ": truncated stream header");
  if (version[0] != stream_major_version)
    throw InputError(m_name + ": stream major version " + std::to_string(version[0]) +
                     " is not supported (this build reads version " +
                     std::to_string(stream_major_version) + ")");
  m_minor = version[1];
  m_good_bytes = 16;
  RecordTag tag;
  if (read_record(tag, m_payload) != Got::record || tag != RecordTag::parameters)
    throw InputError(m_name + ": stream does not start with a parameters record" +
                     (m_problem.empty() ? "" : " (" + m_problem + ")"));
  ByteReader in(m_payload, "parameters record");
  const auto count = in.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < count; ++k) {
    std::string key = in.get_string<std::uint32_t>();
    m_parameters[key] = in.get_string<std::uint32_t>();
  }
}

StreamReader::~StreamReader() {
  if (m_file && m_file != stdin) std::fclose(m_file);
}

StreamReader::Got StreamReader::read_record(RecordTag& tag, std::vector<unsigned char>& payload) {
  const std::string at = " at byte " + std::to_string(m_good_bytes) + " after " +
                         std::to_string(m_records) + " complete records";
  unsigned char header[16];
  const std::size_t got = std::fread(header, 1, 16, m_file);
  if (got != 16) {
    m_problem = got == 0 ? "stream ends without an end-of-stream record" + at
                         : "stream truncated inside a record header" + at;
    return Got::damaged;
  }
  std::uint32_t t, header_crc;
  std::uint64_t length;
  std::memcpy(&t, header, 4);
  std::memcpy(&length, header + 4, 8);
  std::memcpy(&header_crc, header + 12, 4);
  if (crc32(header, 12) != header_crc) {
    m_problem = "corrupt record header (CRC mismatch)" + at;
    return Got::damaged;
  }
  // The payload is read in pieces, the buffer growing with what arrives: a damaged length
  // (a header that a writer got wrong) must end the stream, not allocate what it claims.
  if (m_size_known && length > m_file_size - std::min(m_file_size, m_good_bytes + 16)) {
    m_problem = "stream truncated or damaged: a record claims " + std::to_string(length) +
                " payload bytes, more than the file holds" + at;
    return Got::damaged;
  }
  constexpr std::uint64_t piece = std::uint64_t(1) << 20;
  payload.clear();
  for (std::uint64_t done = 0; done < length;) {
    const std::uint64_t want = std::min(piece, length - done);
    payload.resize(static_cast<std::size_t>(done + want));
    const std::size_t n = std::fread(payload.data() + done, 1, static_cast<std::size_t>(want), m_file);
    done += n;
    if (n != want) {
      m_problem = "stream truncated inside a record (" + std::to_string(done) + " of " +
                  std::to_string(length) + " payload bytes)" + at;
      return Got::damaged;
    }
  }
  std::uint32_t payload_crc = 0;
  if (std::fread(&payload_crc, 4, 1, m_file) != 1) {
    m_problem = "stream truncated inside a record" + at;
    return Got::damaged;
  }
  if (crc32(payload.data(), payload.size()) != payload_crc) {
    m_problem = "corrupt record payload (CRC mismatch)" + at;
    return Got::damaged;
  }
  tag = static_cast<RecordTag>(t);
  m_good_bytes += 20 + length;
  ++m_records;
  if (tag != RecordTag::end) return Got::record;
  // The end record counts the records before it, and nothing follows it.
  std::uint64_t counted = 0;
  if (payload.size() != 8 || (std::memcpy(&counted, payload.data(), 8), counted != m_records - 1)) {
    m_problem = "the end-of-stream record does not count the " + std::to_string(m_records - 1) +
                " records before it" + at;
    return Got::damaged;
  }
  std::uint64_t trailing = 0;
  for (int c; (c = std::fgetc(m_file)) != EOF;) ++trailing;
  if (trailing > 0) {
    m_problem = std::to_string(trailing) + " bytes after the end-of-stream record at byte " +
                std::to_string(m_good_bytes) + " (another stream appended?)";
    return Got::damaged;
  }
  return Got::end;
}

std::optional<Record> StreamReader::next() {
  while (!m_done) {
    RecordTag tag;
    const Got got = read_record(tag, m_payload);
    if (got != Got::record) {
      m_done = true;
      break;
    }
    try {
      switch (tag) {
        case RecordTag::frame: {
          Frame frame = decode_frame(m_payload, m_minor);
          frame.validate();  // damage behind a correct checksum (a faulty writer) is named here
          m_order.check(frame.step, frame.time, frame.strain, frame.size(), true);
          return frame;
        }
        case RecordTag::observables: {
          Observables o = decode_observables(m_payload);
          m_order.check(o.step, o.time, o.strain, 0, false);
          return o;
        }
        case RecordTag::incomplete: {
          ByteReader in(m_payload, "incomplete record");
          const std::string text = in.get_string<std::uint32_t>(4096);
          if (m_noted.empty()) m_noted = "a copy of an incomplete source (" + text + ")";
          continue;
        }
        default:
          throw InputError("unknown record tag " + std::to_string(static_cast<std::uint32_t>(tag)));
      }
    } catch (const InputError& e) {
      throw InputError(m_name + ": record " + std::to_string(m_records) + ": " + e.what());
    }
  }
  return std::nullopt;
}

std::uint64_t truncate_stream(const std::string& path, std::uint64_t size) {
  if (::truncate(path.c_str(), static_cast<off_t>(size)) != 0)
    throw InputError("cannot truncate " + path + ": " + system_error());
  return size;
}

}  // namespace gs
