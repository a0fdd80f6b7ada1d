#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "archive.hpp"
#include "error.hpp"
#include "fixtures.hpp"
#include "h5.hpp"
#include "stream.hpp"

using namespace gs;

#ifndef GS_SOURCE_DIR
#error "GS_SOURCE_DIR must point at the source tree"
#endif

namespace {

std::vector<Record> sample_records() {
  std::vector<Record> records;
  records.emplace_back(test::random_frame(40, 0, Box(10.0, 8.0, 0.0), 25, 1));
  records.emplace_back(test::sample(0));
  records.emplace_back(test::random_frame(40, 10, Box(10.0, 8.3, 2.2), 0, 2));
  records.emplace_back(test::sample(10));
  records.emplace_back(test::random_frame(40, 20, Box(10.0, 7.7, -4.9), 33, 3));
  for (auto& r : records)  // grains keep their radii, masses and ids across frames
    if (auto* f = std::get_if<Frame>(&r)) {
      const auto& first = std::get<Frame>(records[0]);
      f->radius = first.radius;
      f->mass = first.mass;
      f->id = first.id;
    }
  return records;
}

void write_archive(const std::string& path, const std::vector<Record>& records) {
  ArchiveWriter writer(path, {{"seed", "42"}, {"command_line", "gs-sim --seed 42"}});
  for (const auto& r : records) writer.write(r);
  writer.close();
}

std::vector<Record> read_all(TrajectoryReader& reader) {
  std::vector<Record> out;
  while (auto r = reader.next()) out.push_back(std::move(*r));
  return out;
}

std::string error_of(const std::string& path) {
  try {
    ArchiveReader reader(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Archive, StreamToArchiveToStreamRoundTripsBitwise) {
  test::TempDir dir;
  const auto records = sample_records();
  {
    StreamWriter stream(dir / "in.gs", {{"seed", "42"}});
    for (const auto& r : records) stream.write(r);
    stream.close();
  }
  {
    StreamReader in(dir / "in.gs");
    ArchiveWriter archive(dir / "run.h5", in.parameters());
    while (auto r = in.next()) archive.write(*r);
    archive.close();
  }
  auto reader = open_reader(dir / "run.h5");
  EXPECT_EQ(reader->parameters().at("seed"), "42");
  {
    StreamWriter out(dir / "out.gs", reader->parameters());
    while (auto r = reader->next()) out.write(*r);
    out.close();
  }
  StreamReader back(dir / "out.gs");
  EXPECT_EQ(read_all(back), records);
  std::ifstream a(dir / "in.gs", std::ios::binary), b(dir / "out.gs", std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}),
            std::string(std::istreambuf_iterator<char>(b), {}));
}

TEST(Archive, EveryLayoutReadsBackTheSameRecords) {
  // The default layout, the compressed one, and that of earlier archives (a chunk per contact
  // row, deflated), with chunks smaller and larger than a frame's contacts.
  test::TempDir dir;
  const auto records = sample_records();
  std::vector<ArchiveLayout> layouts(4);
  layouts[1].compress = true;
  layouts[2] = {.contact_rows = 1, .observable_rows = 256, .compress = true};
  layouts[3] = {.contact_rows = 3, .observable_rows = 1, .compress = false};
  for (std::size_t k = 0; k < layouts.size(); ++k) {
    const auto path = dir / ("run" + std::to_string(k) + ".h5");
    {
      ArchiveWriter archive(path, {{"seed", "42"}}, layouts[k]);
      for (const auto& r : records) archive.write(r);
      archive.close();
    }
    ArchiveReader reader(path);
    EXPECT_EQ(read_all(reader), records) << "layout " << k;
    // Frames at random, against their chunks' edges.
    EXPECT_EQ(reader.read_frame(2), std::get<Frame>(records[4])) << "layout " << k;
    EXPECT_EQ(reader.read_frame(0), std::get<Frame>(records[0])) << "layout " << k;
  }
}

TEST(Archive, RandomAccessReadsTheRequestedFrame) {
  test::TempDir dir;
  const auto records = sample_records();
  write_archive(dir / "run.h5", records);
  ArchiveReader reader(dir / "run.h5");
  ASSERT_EQ(reader.frame_count(), 3u);
  EXPECT_EQ(reader.grain_count(), 40u);
  EXPECT_EQ(reader.read_frame(2), std::get<Frame>(records[4]));
  EXPECT_EQ(reader.read_frame(1).contacts.size(), 0u);
  EXPECT_EQ(reader.observables().size(), 2u);
  EXPECT_THROW(reader.read_frame(3), InputError);
}

TEST(Archive, WriterLeavesNoFileUntilClosed) {
  test::TempDir dir;
  {
    ArchiveWriter writer(dir / "run.h5", {});
    writer.write(std::get<Frame>(sample_records()[0]));
    EXPECT_FALSE(std::filesystem::exists(dir / "run.h5"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "run.h5"));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path)) << "temporary file left behind";
}

TEST(Archive, RejectsUnknownMajorVersionNamingFileAndDataset) {
  test::TempDir dir;
  write_archive(dir / "run.h5", sample_records());
  {
    auto file = h5::Handle(H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose,
                           "open");
    auto group = h5::open_group(file.get(), "/h5md");
    h5::check(H5Adelete(group.get(), "version"), "delete");
    h5::write_int_attribute(group.get(), "version", {2, 0});
  }
  const std::string message = error_of(dir / "run.h5");
  EXPECT_NE(message.find("run.h5"), std::string::npos) << message;
  EXPECT_NE(message.find("/h5md version 2"), std::string::npos) << message;
}

TEST(Archive, RejectsWrongDatasetShapeNamingFileAndDataset) {
  test::TempDir dir;
  write_archive(dir / "run.h5", sample_records());
  {
    auto file = h5::Handle(H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose,
                           "open");
    h5::check(H5Ldelete(file.get(), "/particles/disks/radius", H5P_DEFAULT), "delete");
    const hsize_t n = 41;
    h5::Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "space");
    h5::Handle set(H5Dcreate2(file.get(), "/particles/disks/radius", H5T_IEEE_F64LE, space.get(),
                              H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   H5Dclose, "create");
  }
  const std::string message = error_of(dir / "run.h5");
  EXPECT_NE(message.find("run.h5"), std::string::npos) << message;
  EXPECT_NE(message.find("/particles/disks/radius"), std::string::npos) << message;
  EXPECT_NE(message.find("[41]"), std::string::npos) << message;
}

TEST(Archive, RejectsFilesThatAreNotArchives) {
  test::TempDir dir;
  { std::ofstream(dir / "empty.h5"); }
  EXPECT_THROW(open_reader(dir / "empty.h5"), InputError);
  EXPECT_THROW(open_reader(dir / "missing.h5"), InputError);
}

TEST(Archive, SchemaTableMatchesTheFormatDocument) {
  std::ifstream doc(std::string(GS_SOURCE_DIR) + "/docs/trajectory-format.md");
  ASSERT_TRUE(doc) << "docs/trajectory-format.md not found";
  std::map<std::string, std::string> rows;  // path -> "type | shape | units"
  for (std::string line; std::getline(doc, line);) {
    if (line.rfind("| `/", 0) != 0) continue;
    std::vector<std::string> cells;
    std::size_t pos = 1;
    while (pos < line.size()) {
      const auto bar = line.find('|', pos);
      if (bar == std::string::npos) break;
      std::string cell = line.substr(pos, bar - pos);
      cell.erase(0, cell.find_first_not_of(" `"));
      cell.erase(cell.find_last_not_of(" `") + 1);
      cells.push_back(cell);
      pos = bar + 1;
    }
    ASSERT_GE(cells.size(), 4u) << line;
    rows[cells[0]] = cells[1] + " | " + cells[2] + " | " + cells[3];
  }
  EXPECT_EQ(rows.size(), schema::datasets.size());
  for (const auto& d : schema::datasets) {
    const std::string expected = std::string(schema::type_name(d.type)) + " | " +
                                 std::string(d.shape) + " | " + std::string(d.units);
    EXPECT_EQ(rows[std::string(d.path)], expected) << d.path;
  }
}

TEST(Archive, IndependentClientsReadTheDocumentedLayout) {
  test::TempDir dir;
  const auto records = sample_records();
  write_archive(dir / "run.h5", records);
  // The expected values, as text with full precision, for the h5py reader to compare against.
  {
    std::ofstream expect(dir / "expected.txt");
    expect.precision(17);
    const auto& last = std::get<Frame>(records[4]);
    expect << last.box.length() << " " << last.box.offset() << " " << last.box.height() << "\n";
    for (std::size_t k = 0; k < last.size(); ++k)
      expect << last.position[k].x << " " << last.position[k].y << " " << last.radius[k] << "\n";
    for (std::size_t k = 0; k < last.contacts.size(); ++k)
      expect << last.contacts.i[k] << " " << last.contacts.j[k] << " "
             << last.contacts.normal_force[k] << "\n";
  }
  const std::string script = std::string(GS_SOURCE_DIR) + "/tests/read_archive.py";
  const std::string command =
      "/usr/bin/python3 " + script + " " + (dir / "run.h5") + " " + (dir / "expected.txt");
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  const std::string dump = "h5dump -H " + (dir / "run.h5") + " > " + (dir / "dump.txt");
  ASSERT_EQ(std::system(dump.c_str()), 0);
  std::ifstream text(dir / "dump.txt");
  const std::string header(std::istreambuf_iterator<char>(text), {});
  EXPECT_NE(header.find("DATASET \"value\""), std::string::npos);
  EXPECT_NE(header.find("( 3, 40, 2 )"), std::string::npos) << header.substr(0, 400);
}
