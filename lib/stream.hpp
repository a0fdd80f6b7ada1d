// The framed binary stream: pipes between tools and the simulator's crash-safe journal.
//
// Layout (little-endian): the 8-byte magic "GSSTRM\r\n", u32 major, u32 minor, then records.
// A record is a 16-byte header {u32 tag, u64 payload length, u32 CRC-32 of the first 12 bytes}
// followed by the payload and the CRC-32 of the payload. The header CRC lets a reader reject a
// damaged length before allocating. The last record has tag END and carries the record count.
// docs/trajectory-format.md gives each payload field by field.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "trajectory.hpp"
#include "whole_output.hpp"

namespace gs {

inline constexpr std::uint32_t stream_major_version = 1;
/// Minor version 1 added the image counts (an optional array after ν_i) and the incomplete
/// record; version 0 streams read as frames without them.
inline constexpr std::uint32_t stream_minor_version = 1;
inline constexpr char stream_magic[8] = {'G', 'S', 'S', 'T', 'R', 'M', '\r', '\n'};

/// `incomplete` (minor version 1): the stream is a copy of a damaged or cut source, whose
/// problem the record's text names; a reader reports the stream incomplete.
enum class RecordTag : std::uint32_t { parameters = 1, frame = 2, observables = 3, incomplete = 4, end = 0x454e44 };

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

/// Writes a stream to a FILE* (owned unless it is stdout). Each record is flushed whole, so a
/// killed writer leaves every earlier record readable.
class StreamWriter final : public TrajectoryWriter {
 public:
  enum class Mode {
    /// Records appear as they are written: a journal, a pipe (gs-sim's own output).
    progressive,
    /// Records are added to an existing stream whose damaged tail and end record were already
    /// cut off (truncate_stream); its records are counted so that the end record is the same
    /// as if it had been written in one go.
    append,
    /// A file appears under its name only complete, at close() (WholeOutput: a FIFO or a
    /// device is written directly): a converted or analysed copy of a run.
    whole,
  };
  /// path "-" writes to stdout.
  StreamWriter(const std::string& path, const Parameters& parameters, Mode mode = Mode::progressive);
  ~StreamWriter() override;
  StreamWriter(const StreamWriter&) = delete;
  StreamWriter& operator=(const StreamWriter&) = delete;

  void write(const Frame& frame) override;
  void write(const Observables& observables) override;
  using TrajectoryWriter::write;
  void close() override;
  /// Marks the stream a copy of a damaged source (an incomplete record, once): readers of it
  /// report it incomplete, through pipes too.
  void note_incomplete(const std::string& problem) override;
  /// Flushes and returns the number of bytes written so far (journal checkpoints use it).
  std::uint64_t flush();

 private:
  /// The header, or the count of an existing stream to append to (the part that may throw).
  void start(const std::string& path, const Parameters& parameters, bool append);
  std::unique_ptr<WholeOutput> m_whole;
  void put_record(RecordTag tag, const std::vector<unsigned char>& payload);
  std::string m_path;
  std::FILE* m_file = nullptr;
  std::uint64_t m_records = 0;
  std::uint64_t m_bytes = 0;
  bool m_noted = false;
  std::vector<unsigned char> m_buffer;
};

class StreamReader final : public TrajectoryReader {
 public:
  /// path "-" reads stdin. Throws InputError if the header is missing or of another version.
  explicit StreamReader(const std::string& path);
  ~StreamReader() override;
  StreamReader(const StreamReader&) = delete;
  StreamReader& operator=(const StreamReader&) = delete;

  const Parameters& parameters() const override { return m_parameters; }
  std::optional<Record> next() override;
  /// The damage met, else what an incomplete record says, else empty.
  const std::string& problem() const override { return m_problem.empty() ? m_noted : m_problem; }
  const std::string& source() const override { return m_name; }
  /// Complete records read so far, the parameters record included.
  std::uint64_t record_count() const { return m_records; }
  /// Bytes from the start of the file to the end of the last complete record read.
  std::uint64_t good_bytes() const { return m_good_bytes; }
  /// The stream's minor version (which optional arrays its frame records carry).
  std::uint32_t minor_version() const { return m_minor; }

 private:
  enum class Got { record, end, damaged };
  /// Magic, version and the parameters record (the constructor's part that may throw).
  void read_header();
  Got read_record(RecordTag& tag, std::vector<unsigned char>& payload);
  std::string m_name;
  std::FILE* m_file = nullptr;
  Parameters m_parameters;
  std::string m_problem;
  bool m_size_known = false;     ///< a regular file, whose size bounds every record
  std::uint64_t m_file_size = 0;
  bool m_done = false;
  std::uint64_t m_records = 0;
  std::uint64_t m_good_bytes = 0;
  std::uint32_t m_minor = 0;
  std::string m_noted;  ///< an incomplete record's text
  FrameOrder m_order;
  std::vector<unsigned char> m_payload;
};

/// Truncates a journal to its last complete record (dropping any end record), so that a resumed
/// run appends to it. Returns the new size in bytes.
std::uint64_t truncate_stream(const std::string& path, std::uint64_t size);

}  // namespace gs
