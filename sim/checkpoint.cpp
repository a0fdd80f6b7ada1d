// The checkpoint codec: the complete dynamical state of a Simulation in a binary file, so that
// a resumed run continues bit for bit (docs/trajectory-format.md, "Checkpoints").
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "bytes.hpp"
#include "error.hpp"
#include "simulation.hpp"
#include "stream.hpp"

namespace gs::sim {

namespace {

// Version 05: the content of 04 with the contact stress's response to the cell's rate after the
// kinetic σ_yy, which the pressure control reads (04 had a CRC-32 of everything before it after
// 03's content, so that a damaged checkpoint is an error rather than another run; the
// arithmetic of the force pass changed in 02 and 03, the pressure control's in 05). Checkpoints
// of other versions are refused.
// Version 06: 05 with the grains' image counts after the extra values.
constexpr char checkpoint_magic[8] = {'G', 'S', 'C', 'K', 'P', 'T', '0', '6'};

/// The checkpoint's values through the one byte codec (lib/bytes.hpp): host values, and vectors
/// and strings after their length as a u64.
class Binary {
 public:
  explicit Binary(std::vector<unsigned char>& out) : m_out(ByteWriter(out)) {}
  Binary(std::span<const unsigned char> in, const std::string& path) : m_in(ByteReader(in, path + ": the checkpoint")) {}
  template <class T>
  void put(const T& v) { m_out->put(v); }
  template <class T>
  void put(const std::vector<T>& v) { m_out->put_vector<std::uint64_t>(v); }
  void put(const std::string& s) { m_out->put_string<std::uint64_t>(s); }
  template <class T>
  void get(T& v) { v = m_in->get<T>(); }
  template <class T>
  void get(std::vector<T>& v) { m_in->get_vector<std::uint64_t>(v); }
  void get(std::string& s) { s = m_in->get_string<std::uint64_t>(1u << 20); }
  bool finished() const { return m_in->finished(); }

 private:
  std::optional<ByteWriter> m_out;
  std::optional<ByteReader> m_in;
};

/// Throws InputError unless the loaded state is one that a run could have written: sizes that
/// agree, finite values, positive radii and masses, grains in the cell, a permutation back to
/// frame order.
void validate_state(const Grains& g, const Box& box, const std::string& path) {
  const std::size_t n = g.position.size();
  auto bad = [&](const std::string& what) { throw InputError(path + ": corrupt checkpoint (" + what + ")"); };
  if (n == 0) bad("no grains");
  if (g.velocity.size() != n || g.force.size() != n || g.omega.size() != n || g.torque.size() != n ||
      g.radius.size() != n || g.mass.size() != n || g.id.size() != n || g.original.size() != n ||
      g.image.size() != n)
    bad("per-grain arrays of different lengths");
  std::vector<bool> seen(n, false);
  for (std::size_t k = 0; k < n; ++k) {
    const bool finite = std::isfinite(g.position[k].x) && std::isfinite(g.position[k].y) &&
                        std::isfinite(g.velocity[k].x) && std::isfinite(g.velocity[k].y) &&
                        std::isfinite(g.force[k].x) && std::isfinite(g.force[k].y) &&
                        std::isfinite(g.omega[k]) && std::isfinite(g.torque[k]);
    if (!finite) bad("a value that is not finite, grain " + std::to_string(k));
    if (!(g.radius[k] > 0) || !std::isfinite(g.radius[k]) || !(g.mass[k] > 0) || !std::isfinite(g.mass[k]))
      bad("radius or mass of grain " + std::to_string(k));
    if (!box.contains(g.position[k])) bad("grain " + std::to_string(k) + " outside the cell");
    if (g.original[k] >= n || seen[g.original[k]]) bad("the order of the grains");
    seen[g.original[k]] = true;
  }
}

}  // namespace

/// Writes and reads the fields of a Simulation in one fixed order.
class CheckpointCodec {
 public:
  static void save(const Simulation& s, Binary& out, const std::vector<std::int64_t>& extra) {
    const Parameters p = s.m_parameters.to_parameters();
    out.put(static_cast<std::uint64_t>(p.size()));
    for (const auto& [k, v] : p) {
      out.put(k);
      out.put(v);
    }
    out.put(static_cast<std::uint8_t>(s.m_control.controls_pressure() ? 1 : 0));
    out.put(s.m_step); out.put(s.m_time); out.put(s.m_strain); out.put(s.m_height_rate);
    out.put(s.m_box.length()); out.put(s.m_box.height()); out.put(s.m_box.offset());
    const Grains& g = s.m_grains;
    out.put(g.position); out.put(g.velocity); out.put(g.force);
    out.put(g.omega); out.put(g.torque); out.put(g.radius); out.put(g.mass); out.put(g.id);
    out.put(g.original);
    std::vector<std::uint32_t> pair_i, pair_j;
    std::vector<double> pair_xi, pair_h;
    for (const Pair& q : s.m_list.pairs) {
      pair_i.push_back(q.i);
      pair_j.push_back(q.j);
      pair_xi.push_back(q.xi);
      pair_h.push_back(q.h);
    }
    out.put(pair_i); out.put(pair_j); out.put(pair_xi); out.put(pair_h);
    out.put(s.m_list.displacement); out.put(s.m_list.reference_height());
    out.put(s.m_list.strain_since_rebuild()); out.put(s.m_list.displacement_max());
    out.put(std::vector<double>(s.m_stress, s.m_stress + 4));
    out.put(std::vector<double>(s.m_contact_stress, s.m_contact_stress + 4));
    out.put(s.m_kinetic_before);
    out.put(s.m_rate_gain);
    out.put(extra);
    out.put(g.image);
  }

  static Simulation load(Binary& in, const std::string& path, std::vector<std::int64_t>& extra) {
    Simulation s;
    std::uint64_t count = 0;
    in.get(count);
    Parameters p;
    for (std::uint64_t k = 0; k < count && k < 1000; ++k) {
      std::string key, value;
      in.get(key);
      in.get(value);
      p[key] = value;
    }
    s.m_parameters = SimParameters::from_parameters(p);
    std::uint8_t pressure_control = 1;  // a bool as written; read as a byte, then checked
    in.get(pressure_control);
    if (pressure_control > 1) throw InputError(path + ": corrupt checkpoint (pressure control flag)");
    in.get(s.m_step); in.get(s.m_time); in.get(s.m_strain); in.get(s.m_height_rate);
    double length, height, offset;
    in.get(length); in.get(height); in.get(offset);
    s.m_box = Box(length, height, offset);
    Grains& g = s.m_grains;
    in.get(g.position); in.get(g.velocity); in.get(g.force);
    in.get(g.omega); in.get(g.torque); in.get(g.radius); in.get(g.mass); in.get(g.id);
    in.get(g.original);
    std::vector<std::uint32_t> pair_i, pair_j;
    std::vector<double> pair_xi, pair_h;
    in.get(pair_i); in.get(pair_j); in.get(pair_xi); in.get(pair_h);
    std::vector<Vec2> displacement;
    double reference_height, strain_since, displacement_max;
    in.get(displacement); in.get(reference_height); in.get(strain_since); in.get(displacement_max);
    std::vector<double> stress, contact_stress;
    in.get(stress);
    in.get(contact_stress);
    in.get(s.m_kinetic_before);
    in.get(s.m_rate_gain);
    in.get(extra);
    in.get(g.image);
    if (pair_j.size() != pair_i.size() || pair_xi.size() != pair_i.size() || pair_h.size() != pair_i.size() ||
        stress.size() != 4 || contact_stress.size() != 4)
      throw InputError(path + ": corrupt checkpoint");
    validate_state(g, s.m_box, path);
    const auto all_finite = [](const auto& values) {
      for (const auto& v : values)
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, Vec2>) {
          if (!std::isfinite(v.x) || !std::isfinite(v.y)) return false;
        } else if (!std::isfinite(v)) {
          return false;
        }
      return true;
    };
    if (!all_finite(pair_xi) || !all_finite(pair_h) || !all_finite(displacement) || !all_finite(stress) ||
        !all_finite(contact_stress) || !(reference_height > 0) || !std::isfinite(reference_height) ||
        !(strain_since >= 0) || !std::isfinite(strain_since) || !(displacement_max >= 0) ||
        !std::isfinite(displacement_max))
      throw InputError(path + ": corrupt checkpoint (neighbour list or stress)");
    if (!std::isfinite(s.m_time) || !std::isfinite(s.m_strain) || !std::isfinite(s.m_height_rate) ||
        s.m_step < 0 || !std::isfinite(s.m_kinetic_before) || !(s.m_rate_gain >= 0) ||
        !std::isfinite(s.m_rate_gain))
      throw InputError(path + ": corrupt checkpoint (clock or stress)");
    if (static_cast<std::int64_t>(g.size()) != s.m_parameters.grains)
      throw InputError(path + ": corrupt checkpoint (number of grains)");
    auto forces = g.force;
    auto torques = g.torque;
    s.initialise_derived();
    s.m_control.set_controls_pressure(pressure_control == 1);
    g.force = std::move(forces);
    g.torque = std::move(torques);
    // No run moves a grain by its own size in one step (it diverges long before: overlaps
    // beyond half a radius are caught), so neither may a loaded state.
    const double dt = s.m_scales.dt;
    for (std::size_t k = 0; k < g.size(); ++k) {
      const double move = std::sqrt(norm2(g.velocity[k])) * dt +
                          std::sqrt(norm2(g.force[k])) * g.inertia[k].inverse_mass * dt * dt;
      const double spin = std::abs(g.omega[k]) * dt + std::abs(g.torque[k]) * g.inertia[k].inverse_inertia * dt * dt;
      if (!(move < 2.0 * g.radius[k]) || !(spin < 1.0))
        throw InputError(path + ": corrupt checkpoint (grain " + std::to_string(k) +
                         " would move farther than its size in one step)");
    }
    // The derived pair data from the saved list, then the list's bookkeeping, so that the next
    // rebuild happens at the same step as in the uninterrupted run.
    std::vector<Pair> pairs(pair_i.size());
    for (std::size_t e = 0; e < pairs.size(); ++e) {
      pairs[e].i = pair_i[e];
      pairs[e].j = pair_j[e];
      pairs[e].xi = pair_xi[e];
      pairs[e].h = pair_h[e];
    }
    try {
      s.m_list.restore(std::move(pairs), g, s.m_box);
      s.adopt_list();
      g.view.resize(s.size());
      for (std::size_t k = 0; k < s.size(); ++k) g.refresh_view(k, s.m_scales.dt);
      s.m_list.restore_bookkeeping(std::move(displacement), reference_height, strain_since, displacement_max);
    } catch (const std::invalid_argument& e) {
      throw InputError(path + ": corrupt checkpoint (" + e.what() + ")");
    }
    std::copy(stress.begin(), stress.end(), s.m_stress);
    std::copy(contact_stress.begin(), contact_stress.end(), s.m_contact_stress);
    return s;
  }
};

void Simulation::save_checkpoint(const std::string& path, const std::vector<std::int64_t>& extra) const {
  const std::string temp = path + ".tmp";
  std::vector<unsigned char> bytes(checkpoint_magic, checkpoint_magic + 8);
  Binary out(bytes);
  CheckpointCodec::save(*this, out, extra);
  const std::uint32_t crc = crc32(bytes.data(), bytes.size());
  ByteWriter(bytes).put(crc);
  {
    std::ofstream file(temp, std::ios::binary | std::ios::trunc);
    if (!file) throw InputError("cannot write checkpoint " + temp + ": " + std::strerror(errno));
    file.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    file.close();
    if (!file) {
      const int error = errno;
      std::filesystem::remove(temp);
      throw InputError("cannot write checkpoint " + temp + ": " + std::strerror(error));
    }
  }
  std::filesystem::rename(temp, path);
}

Simulation Simulation::load_checkpoint(const std::string& path, std::vector<std::int64_t>& extra) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError("cannot open checkpoint " + path + ": " + std::strerror(errno));
  std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) throw InputError("cannot read checkpoint " + path + ": " + std::strerror(errno));
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), checkpoint_magic, 6) == 0 &&
      std::memcmp(bytes.data(), checkpoint_magic, 8) != 0)
    throw InputError(path + ": checkpoint of another gs-sim version (format " + bytes.substr(6, 2) +
                     ", this one reads " + std::string(checkpoint_magic + 6, 2) +
                     "); restart the run, or start a new one from its last frame");
  if (bytes.size() < 12 || std::memcmp(bytes.data(), checkpoint_magic, 8) != 0)
    throw InputError(path + ": not a gs-sim checkpoint");
  std::uint32_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - 4, 4);
  bytes.resize(bytes.size() - 4);
  if (crc32(bytes.data(), bytes.size()) != stored)
    throw InputError(path + ": corrupt checkpoint (checksum mismatch)");
  Binary in(std::span(reinterpret_cast<const unsigned char*>(bytes.data()) + 8, bytes.size() - 8), path);
  try {
    Simulation loaded = CheckpointCodec::load(in, path, extra);
    if (!in.finished()) throw InputError(path + ": corrupt checkpoint (bytes after its end)");
    return loaded;
  } catch (const UsageError& e) {  // parameters or a cell that do not make a run
    throw InputError(path + ": corrupt checkpoint (" + e.what() + ")");
  } catch (const std::length_error& e) {
    throw InputError(path + ": corrupt checkpoint (" + e.what() + ")");
  } catch (const std::bad_alloc&) {
    throw InputError(path + ": corrupt checkpoint (sizes beyond memory)");
  }
}

}  // namespace gs::sim
