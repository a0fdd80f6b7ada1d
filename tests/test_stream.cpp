#include <gtest/gtest.h>

#include <cstring>

#include <filesystem>
#include <fstream>

#include "error.hpp"
#include "fixtures.hpp"
#include "stream.hpp"

using namespace gs;

namespace {

std::vector<Record> sample_records() {
  std::vector<Record> records;
  records.emplace_back(test::random_frame(50, 0, Box(10.0, 8.0, 0.0), 30, 1));
  records.emplace_back(test::sample(0));
  records.emplace_back(test::sample(5));
  records.emplace_back(test::random_frame(50, 10, Box(10.0, 8.5, 3.7), 0, 2));  // no contacts
  records.emplace_back(test::random_frame(50, 20, Box(10.0, 7.9, -4.99), 45, 3));
  records.emplace_back(test::sample(20));
  return records;
}

Parameters sample_parameters() { return {{"grains", "50"}, {"seed", "1"}, {"note", "a b\tc"}}; }

std::vector<Record> read_all(TrajectoryReader& reader) {
  std::vector<Record> out;
  while (auto r = reader.next()) out.push_back(std::move(*r));
  return out;
}

std::vector<char> slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void spit(const std::string& path, const std::vector<char>& bytes, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(size));
}

}  // namespace

TEST(Crc32, MatchesTheStandardCheckValue) {
  // The CRC-32/ISO-HDLC check value of "123456789" is 0xCBF43926 (the catalogue's definition).
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u);
}

TEST(Stream, StreamRoundTripsExactly) {
  test::TempDir dir;
  const auto records = sample_records();
  {
    StreamWriter writer(dir / "a.gs", sample_parameters());
    for (const auto& r : records) writer.write(r);
    writer.close();
  }
  StreamReader reader(dir / "a.gs");
  EXPECT_EQ(reader.parameters(), sample_parameters());
  EXPECT_EQ(read_all(reader), records);
  EXPECT_TRUE(reader.problem().empty()) << reader.problem();
}

TEST(Stream, TruncatedStreamKeepsCompleteFrames) {
  test::TempDir dir;
  const auto records = sample_records();
  std::vector<std::uint64_t> ends;  // file size after each record
  {
    StreamWriter writer(dir / "full.gs", sample_parameters());
    for (const auto& r : records) {
      writer.write(r);
      ends.push_back(writer.flush());
    }
    writer.close();
  }
  const auto bytes = slurp(dir / "full.gs");
  // Every byte offset inside the last frame record (records[4]) and the records after it.
  for (std::uint64_t cut = ends[3]; cut < bytes.size(); ++cut) {
    spit(dir / "cut.gs", bytes, cut);
    StreamReader reader(dir / "cut.gs");
    const auto got = read_all(reader);
    std::size_t complete = 0;
    while (complete < ends.size() && ends[complete] <= cut) ++complete;
    ASSERT_EQ(got.size(), complete) << "cut at " << cut;
    for (std::size_t k = 0; k < complete; ++k) EXPECT_EQ(got[k], records[k]);
    EXPECT_FALSE(reader.problem().empty()) << "cut at " << cut << " not reported";
  }
}

TEST(Stream, FlippedByteIsCaughtByCrc) {
  test::TempDir dir;
  const auto records = sample_records();
  std::uint64_t start_of_last = 0;
  {
    StreamWriter writer(dir / "full.gs", sample_parameters());
    for (std::size_t k = 0; k < records.size(); ++k) {
      if (k == 4) start_of_last = writer.flush();
      writer.write(records[k]);
    }
    writer.close();
  }
  auto bytes = slurp(dir / "full.gs");
  for (std::uint64_t at : {start_of_last + 2, start_of_last + 7, start_of_last + 40,
                           start_of_last + 500}) {
    auto damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x10);
    spit(dir / "bad.gs", damaged, damaged.size());
    StreamReader reader(dir / "bad.gs");
    const auto got = read_all(reader);
    EXPECT_EQ(got.size(), 4u) << "flip at " << at;
    EXPECT_NE(reader.problem().find("CRC"), std::string::npos) << reader.problem();
  }
}

TEST(Stream, RejectsForeignFilesAndOtherVersions) {
  test::TempDir dir;
  spit(dir / "text.gs", std::vector<char>{'h', 'e', 'l', 'l', 'o'}, 5);
  EXPECT_THROW(StreamReader(dir / "text.gs"), InputError);
  {
    StreamWriter writer(dir / "v.gs", {});
    writer.close();
  }
  auto bytes = slurp(dir / "v.gs");
  bytes[8] = 9;  // major version
  spit(dir / "v.gs", bytes, bytes.size());
  try {
    StreamReader reader(dir / "v.gs");
    FAIL() << "version 9 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version 9"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("v.gs"), std::string::npos) << e.what();
  }
}

TEST(Frame, ValidateNamesTheOffendingParticle) {
  auto f = test::random_frame(10, 3, Box(5.0, 5.0, 1.0), 2, 9);
  EXPECT_NO_THROW(f.validate());
  f.radius[4] = -0.5;
  try {
    f.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("particle 4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-0.5"), std::string::npos) << e.what();
  }
  f.radius[4] = 0.5;
  f.position[7].x = NAN;
  EXPECT_THROW(f.validate(), InputError);
  f.position[7] = {5.0, 1.0};  // x = L is outside [0, L)
  EXPECT_THROW(f.validate(), InputError);
  f.position[7] = {1.0, 1.0};
  f.velocity[2].y = INFINITY;
  EXPECT_THROW(f.validate(), InputError);
}

TEST(Stream, ARefusedFileIsClosedAgain) {
  // A reader whose constructor throws (not a stream) must not keep the file open: a process
  // that tries many files (a fuzzer, a batch over a directory) would run out of descriptors.
  const std::string path = ::testing::TempDir() + "/gs-not-a-stream.bin";
  std::ofstream(path) << "not a granshear stream at all";
  auto open_files = [] {
    std::size_t n = 0;
    for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) n += entry.exists() ? 1 : 0;
    return n;
  };
  const std::size_t before = open_files();
  for (int k = 0; k < 200; ++k) EXPECT_THROW(StreamReader{path}, InputError);
  EXPECT_EQ(open_files(), before);
}

// The streams of the committed corpus (tests/fuzz/corpus/stream), written by earlier builds,
// read and written again: the same bytes for a stream of this minor version, so that the codec
// walking frame_arrays writes what every saved run holds; a stream of an older minor version
// (no image counts) reads to the same records, whose rewrite then rewrites to the same bytes.
// Damaged ones (cut.gs) and inputs that are no stream are skipped.
TEST(Stream, CorpusStreamsRewriteToTheSameBytes) {
  const auto corpus = std::filesystem::path(GS_SOURCE_DIR) / "tests/fuzz/corpus/stream";
  test::TempDir dir;
  int rewritten = 0, older = 0, with_images = 0;
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  const auto rewrite = [](StreamReader& reader, const std::vector<Record>& records, const std::filesystem::path& to) {
    StreamWriter writer(to, reader.parameters());
    for (const Record& r : records) writer.write(r);
    writer.close();
  };
  for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
    std::unique_ptr<StreamReader> opened;
    try {
      opened = std::make_unique<StreamReader>(entry.path());
    } catch (const InputError&) {
      continue;  // a fuzzer's input that is no stream
    }
    StreamReader& reader = *opened;
    std::vector<Record> records = read_all(reader);
    if (!reader.problem().empty()) continue;
    const auto copy = dir / entry.path().filename();
    rewrite(reader, records, copy);
    if (reader.minor_version() == stream_minor_version) {
      EXPECT_EQ(slurp(entry.path()), slurp(copy)) << entry.path();
      for (const Record& r : records)
        if (const Frame* f = std::get_if<Frame>(&r); f && !f->image.empty()) ++with_images;
    } else {
      ++older;
      StreamReader again(copy);
      EXPECT_EQ(read_all(again), records) << entry.path();
      const auto twice = dir / ("twice-" + entry.path().filename().string());
      rewrite(again, records, twice);
      EXPECT_EQ(slurp(copy), slurp(twice)) << entry.path();
    }
    ++rewritten;
  }
  EXPECT_GE(older, 3);        // dense, dilute and tessellated streams of minor version 0
  EXPECT_GE(with_images, 1);  // a stream of this version whose frames carry image counts
EXPECT_GE(rewritten, 3);  // the corpus holds complete streams to rewrite (dense, dilute, tessellated)
}

// A reader validates what it reads, not only that it was not damaged: records with valid
// checksums whose values no run writes are refused, each naming the record and the value.
TEST(Stream, ValuesNoRunWritesAreRefusedBehindValidChecksums) {
  test::TempDir dir;
  const auto refused = [&](const std::vector<Record>& records, const std::string& expected) {
    const auto path = dir / "bad.gs";
    {
      StreamWriter writer(path, sample_parameters());
      for (const auto& r : records) writer.write(r);
      writer.close();
    }
    StreamReader reader(path);
    try {
      read_all(reader);
    } catch (const InputError& e) {
      return std::string(e.what()).find(expected) != std::string::npos ? testing::AssertionSuccess()
                                                                       : testing::AssertionFailure() << e.what();
    }
    return testing::AssertionFailure() << "read without error; expected " << expected;
  };
  const Frame good = test::random_frame(50, 10, Box(10.0, 8.0, 1.0), 20, 1);
  Frame twice = good;
  twice.id[7] = twice.id[3];
  EXPECT_TRUE(refused({twice}, "grain id " + std::to_string(good.id[3]) + " appears twice"));
  Frame negative = good;
  negative.id[0] = -4;
  EXPECT_TRUE(refused({negative}, "grain id -4 is negative"));
  Frame huge = good;
  huge.radius[5] = 1e300;
  EXPECT_TRUE(refused({huge}, "is not below half the cell's smaller side (4)"));
  Frame later = test::random_frame(50, 20, Box(10.0, 8.0, 1.0), 20, 2);
  Frame backwards = later;
  backwards.strain = good.strain - 0.5;
  EXPECT_TRUE(refused({good, backwards}, "runs backwards"));
  EXPECT_TRUE(refused({later, good}, "records out of step order"));
  EXPECT_TRUE(refused({good, test::sample(20), later}, "records out of step order"));  // frame after its observables
  EXPECT_TRUE(refused({good, test::random_frame(49, 20, Box(10.0, 8.0, 1.0), 20, 2)}, "has 49 grains where"));
  EXPECT_TRUE(refused({test::sample(20), test::sample(10)}, "observables at step 10"));
  // A Lees-Edwards offset of 1e300, written with its checksums right: refused, not wrapped.
  const auto path = dir / "offset.gs";
  {
    StreamWriter writer(path, sample_parameters());
    writer.write(good);
    writer.close();
  }
  std::vector<char> bytes = slurp(path);
  const std::string marker(reinterpret_cast<const char*>(&good.step), 8);
  // The frame record: after the 16-byte header, the payload starts with step, time, strain, L, H, δ.
  const std::size_t payload = std::string(bytes.begin(), bytes.end()).find(marker);
  ASSERT_NE(payload, std::string::npos);
  const double far = 1e300;
  std::memcpy(&bytes[payload + 40], &far, 8);
  std::uint64_t length;
  std::memcpy(&length, &bytes[payload - 12], 8);
  const std::uint32_t crc = crc32(&bytes[payload], length);
  std::memcpy(&bytes[payload + length], &crc, 4);
  spit(path, bytes, bytes.size());
  StreamReader reader(path);
  try {
    read_all(reader);
    ADD_FAILURE() << "an offset of 1e300 was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside [-L/2, L/2] (L = 10)"), std::string::npos) << e.what();
  }
}
