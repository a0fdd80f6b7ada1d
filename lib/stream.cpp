#include "stream.hpp"

#include <zlib.h>

#include <sys/stat.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstring>

#include "error.hpp"

static_assert(std::endian::native == std::endian::little,
              "the stream codec writes host doubles as little-endian bytes");

namespace gs {

namespace {


/// Appends plain values to a byte buffer.
class Out {
 public:
  explicit Out(std::vector<unsigned char>& buffer) : m_buffer(buffer) { m_buffer.clear(); }
  template <class T>
  void put(const T& value) {
    put_array(&value, 1);
  }
  template <class T>
  void put_array(const T* data, std::size_t n) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(data);
    m_buffer.insert(m_buffer.end(), bytes, bytes + n * sizeof(T));
  }
  void put_string(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    put_array(s.data(), s.size());
  }

 private:
  std::vector<unsigned char>& m_buffer;
};

/// Reads plain values from a payload, throwing if the payload is shorter than its fields say.
class In {
 public:
  In(const std::vector<unsigned char>& buffer, const char* what) : m_buffer(buffer), m_what(what) {}
  template <class T>
  T get() {
    T value;
    get_array(&value, 1);
    return value;
  }
  template <class T>
  void get_array(T* data, std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (n > m_buffer.size() || bytes > m_buffer.size() - m_pos)
      throw InputError(std::string(m_what) + " record is shorter than its fields");
    if (bytes == 0) return;  // an empty array may have no storage: memcpy needs valid pointers
    std::memcpy(data, m_buffer.data() + m_pos, bytes);
    m_pos += bytes;
  }
  template <class T>
  void get_vector(std::vector<T>& v, std::uint64_t n) {
    if (n > m_buffer.size()) throw InputError(std::string(m_what) + " record has a bad count");
    v.resize(n);
    get_array(v.data(), n);
  }
  std::string get_string() {
    const auto n = get<std::uint32_t>();
    std::string s(n > m_buffer.size() ? 0 : n, '\0');
    if (n > m_buffer.size()) throw InputError(std::string(m_what) + " record has a bad string");
    get_array(s.data(), n);
    return s;
  }
  bool finished() const { return m_pos == m_buffer.size(); }

 private:
  const std::vector<unsigned char>& m_buffer;
  const char* m_what;
  std::size_t m_pos = 0;
};

void encode(const Frame& f, std::vector<unsigned char>& buffer) {
  Out out(buffer);
  out.put(f.step);
  out.put(f.time);
  out.put(f.strain);
  out.put(f.box.length());
  out.put(f.box.height());
  out.put(f.box.offset());
  const std::uint64_t n = f.size();
  out.put(n);
  out.put_array(f.position.data(), n);
  out.put_array(f.velocity.data(), n);
  out.put_array(f.angular_velocity.data(), n);
  out.put_array(f.radius.data(), n);
  out.put_array(f.mass.data(), n);
  out.put_array(f.id.data(), n);
  const std::uint64_t c = f.contacts.size();
  out.put(c);
  out.put_array(f.contacts.i.data(), c);
  out.put_array(f.contacts.j.data(), c);
  out.put_array(f.contacts.normal_force.data(), c);
  out.put_array(f.contacts.tangential_force.data(), c);
  out.put_array(f.contacts.overlap.data(), c);
  const std::uint64_t fields = f.local_solid_fraction.size();
  out.put(fields);
  out.put_array(f.local_solid_fraction.data(), fields);
}

Frame decode_frame(const std::vector<unsigned char>& buffer) {
  In in(buffer, "frame");
  Frame f;
  f.step = in.get<std::int64_t>();
  f.time = in.get<double>();
  f.strain = in.get<double>();
  const double length = in.get<double>();
  const double height = in.get<double>();
  const double offset = in.get<double>();
  try {
    f.box = Box(length, height, offset);
  } catch (const UsageError& e) {
    throw InputError(std::string("frame at step ") + std::to_string(f.step) + ": " + e.what());
  }
  const auto n = in.get<std::uint64_t>();
  in.get_vector(f.position, n);
  in.get_vector(f.velocity, n);
  in.get_vector(f.angular_velocity, n);
  in.get_vector(f.radius, n);
  in.get_vector(f.mass, n);
  in.get_vector(f.id, n);
  const auto c = in.get<std::uint64_t>();
  in.get_vector(f.contacts.i, c);
  in.get_vector(f.contacts.j, c);
  in.get_vector(f.contacts.normal_force, c);
  in.get_vector(f.contacts.tangential_force, c);
  in.get_vector(f.contacts.overlap, c);
  const auto fields = in.get<std::uint64_t>();
  if (fields != 0 && fields != n) throw InputError("frame record has a local solid fraction of bad length");
  in.get_vector(f.local_solid_fraction, fields);
  if (!in.finished()) throw InputError("frame record is longer than its fields");
  return f;
}

void encode(const Observables& o, std::vector<unsigned char>& buffer) {
  Out out(buffer);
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
  In in(buffer, "observables");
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

StreamWriter::StreamWriter(const std::string& path, const Parameters& parameters, bool append)
    : m_path(path == "-" ? "stdout" : path) {
  if (path == "-") {
    m_file = stdout;
  } else {
    m_file = std::fopen(path.c_str(), append ? "ab" : "wb");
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
    m_records = existing.record_count();
    return;
  }
  const std::uint32_t version[2] = {stream_major_version, stream_minor_version};
  if (std::fwrite(stream_magic, 1, sizeof stream_magic, m_file) != sizeof stream_magic ||
      std::fwrite(version, sizeof version, 1, m_file) != 1)
    throw InputError("cannot write to " + m_path + ": " + system_error());
  m_bytes = sizeof stream_magic + sizeof version;
  Out out(m_buffer);
  out.put(static_cast<std::uint64_t>(parameters.size()));
  for (const auto& [key, value] : parameters) {
    out.put_string(key);
    out.put_string(value);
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

void StreamWriter::close() {
  if (!m_file) return;
  Out out(m_buffer);
  out.put(m_records);
  put_record(RecordTag::end, m_buffer);
  const bool ok = m_file == stdout ? std::fflush(m_file) == 0 : std::fclose(m_file) == 0;
  m_file = nullptr;
  if (!ok) throw InputError("cannot close " + m_path + ": " + system_error());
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
  m_good_bytes = 16;
  RecordTag tag;
  if (read_record(tag, m_payload) != Got::record || tag != RecordTag::parameters)
    throw InputError(m_name + ": stream does not start with a parameters record" +
                     (m_problem.empty() ? "" : " (" + m_problem + ")"));
  In in(m_payload, "parameters");
  const auto count = in.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < count; ++k) {
    std::string key = in.get_string();
    m_parameters[key] = in.get_string();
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
          Frame frame = decode_frame(m_payload);
          frame.validate();  // damage behind a correct checksum (a faulty writer) is named here
          return frame;
        }
        case RecordTag::observables: return decode_observables(m_payload);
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
