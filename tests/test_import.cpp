#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "error.hpp"
#include "frame_observables.hpp"
#include "lammps_dump.hpp"
#include "simulation.hpp"

using namespace gs;

namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const auto path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& path, const char* rows) {
  try {
    analyze::LammpsDumpReader reader(path, rows);
    analyze::DumpSnapshot s;
    while (reader.next(s)) {
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Whether a frame's contact list carries every force on its grains: not so in a step where a
/// contact opened, whose dashpot still acts for the part of the step it filled (docs/model.md)
/// while the list holds the pairs with h > 0 only.
bool list_carries_every_force(const Frame& f, const std::vector<Vec2>& forces) {
  std::vector<Vec2> sum(f.size());
  const ContactList& c = f.contacts;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec2 r = f.box.minimum_image(f.position[c.j[k]] - f.position[c.i[k]]);
    const Vec2 n = r * (1.0 / norm(r));
    const Vec2 on_j = c.normal_force[k] * n + c.tangential_force[k] * perp(n);
    sum[c.j[k]] += on_j;
    sum[c.i[k]] -= on_j;
  }
  for (std::size_t k = 0; k < f.size(); ++k)
    if (norm(sum[k] - forces[k]) > 1e-9 * (1.0 + norm(forces[k]))) return false;
  return true;
}

}  // namespace

// The observables recomputed from a frame's grains and contacts are the engine's own: the
// stress from f ⊗ r_ij and m δv ⊗ δv, ν, z and E_k, in a cohesive sheared packing (attractive
// and repulsive contacts, pairs across the Lees–Edwards boundary).
TEST(FrameObservables, AreTheEnginesForTheSameStep) {
  SimParameters p;
  p.grains = 300;
  p.cohesion_number = 1.0;
  sim::Simulation s(p);
  int checked = 0, opened = 0;
  for (int block = 0; block < 120; ++block) {
    s.advance(block < 10 ? 2500 : 97 + block % 13);
    const Frame f = s.frame();
    const Observables engine = s.observe();
    const Observables o = analyze::frame_observables(f, p.inertial_number);
    EXPECT_NEAR(o.solid_fraction, engine.solid_fraction, 1e-14);
    EXPECT_EQ(o.coordination, engine.coordination);
    EXPECT_NEAR(o.kinetic_energy, engine.kinetic_energy, 1e-12 * engine.kinetic_energy);
    EXPECT_EQ(o.height, engine.height);
    double scale = 0.0;
    for (double v : engine.stress) scale = std::max(scale, std::abs(v));
    if (!list_carries_every_force(f, s.forces())) {
      ++opened;  // the opened pair's remainder is outside the list, hence outside o.stress
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(o.stress[c], engine.stress[c], 0.05 * scale);
      continue;
    }
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(o.stress[c], engine.stress[c], 1e-10 * scale) << "block " << block << " component " << c;
    if (f.contacts.size() > 100) ++checked;
  }
  EXPECT_GT(checked, 90);   // most blocks were dense, and their lists complete
  EXPECT_LT(opened, 12);    // a contact opening in the very step observed is rare
}

// LAMMPS writes a triclinic box as its bounding box, xlo_bound = xlo + min(0, xy) and
// xhi_bound = xhi + max(0, xy); the reader gives back xlo, xhi and the tilt, and the time item.
TEST(LammpsDump, UndoesTheTriclinicBoundingBox) {
  const auto path = write_file("gs_dump_tilt.txt",
                               "ITEM: TIME\n0.5\nITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n2\n"
                               "ITEM: BOX BOUNDS xy xz yz pp pp pp\n-3 10 -3\n0 8 0\n-0.5 0.5 0\n"
                               "ITEM: ATOMS id x y\n2 1.5 2\n1 0.5 1\n"
                               "ITEM: TIMESTEP\n20\nITEM: NUMBER OF ATOMS\n1\n"
                               "ITEM: BOX BOUNDS pp pp pp\n1 11\n-1 7\n-0.5 0.5\n"
                               "ITEM: ATOMS id x y\n1 2 3\n");
  analyze::LammpsDumpReader reader(path, "ATOMS");
  analyze::DumpSnapshot s;
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(s.step, 10);
  EXPECT_EQ(s.time, 0.5);
  EXPECT_TRUE(s.triclinic);
  EXPECT_EQ(s.xlo, 0.0);
  EXPECT_EQ(s.xhi, 10.0);
  EXPECT_EQ(s.xy, -3.0);
  EXPECT_EQ(s.rows, 2u);
  EXPECT_EQ(s.at(0, s.column("id")), 2.0);
  EXPECT_EQ(s.at(1, s.column("y")), 1.0);
  ASSERT_TRUE(reader.next(s));
  EXPECT_FALSE(s.triclinic);
  EXPECT_TRUE(std::isnan(s.time));
  EXPECT_EQ(s.xlo, 1.0);
  EXPECT_EQ(s.yhi, 7.0);
  EXPECT_FALSE(reader.next(s));
}

// A malformed dump is one error naming the file, the snapshot, its step, the line and the value.
TEST(LammpsDump, MalformedInputNamesTheSnapshotLineAndValue) {
  const std::string head = "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 4\n0 4\n0 1\n";
  const auto bad_value = write_file("gs_dump_bad.txt", head + "ITEM: ATOMS id x y\n1 0.5 1\n2 0.7q 1\n");
  EXPECT_NE(error_of(bad_value, "ATOMS").find("snapshot 0 (step 5), line 11: row 1, column x: '0.7q' is not a number"),
            std::string::npos)
      << error_of(bad_value, "ATOMS");
  const auto truncated = write_file("gs_dump_cut.txt", head + "ITEM: ATOMS id x y\n1 0.5 1\n");
  EXPECT_NE(error_of(truncated, "ATOMS").find("the file ends after 1 of 2 rows"), std::string::npos);
  const auto wall = write_file("gs_dump_wall.txt",
                               "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS pp fm pp\n0 4\n0 4\n0 1\n"
                               "ITEM: ATOMS id x y\n");
  EXPECT_NE(error_of(wall, "ATOMS").find("not periodic in y (boundary 'fm')"), std::string::npos);
  const auto backwards = write_file("gs_dump_back.txt", head + "ITEM: ATOMS id x y\n1 0.5 1\n2 1 1\n" + head +
                                                            "ITEM: ATOMS id x y\n1 0.5 1\n2 1 1\n");
  EXPECT_NE(error_of(backwards, "ATOMS").find("step 5 follows step 5"), std::string::npos);
  EXPECT_NE(error_of(bad_value, "ENTRIES").find("per-atom rows"), std::string::npos) << error_of(bad_value, "ENTRIES");
}
