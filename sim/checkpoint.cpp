// The checkpoint codec: the complete dynamical state of a Simulation in a binary file, so that
// a resumed run continues bit for bit (docs/trajectory-format.md, "Checkpoints").
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "error.hpp"
#include "simulation.hpp"

namespace gs::sim {

namespace {

// Version 03: the arithmetic of the force loop changed in 02 and again in 03 (rounding differs),
// so a run checkpointed by an older gs-sim would not continue bit for bit; such checkpoints are
// refused.
constexpr char checkpoint_magic[8] = {'G', 'S', 'C', 'K', 'P', 'T', '0', '3'};

/// Little-endian native values and length-prefixed vectors and strings.
class Binary {
 public:
  Binary(std::fstream& file, const std::string& path) : m_file(file), m_path(path) {}
  template <class T>
  void put(const T& v) { m_file.write(reinterpret_cast<const char*>(&v), sizeof v); }
  template <class T>
  void put(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    m_file.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    m_file.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  template <class T>
  void get(T& v) {
    m_file.read(reinterpret_cast<char*>(&v), sizeof v);
    if (!m_file) throw InputError(m_path + ": truncated checkpoint");
  }
  template <class T>
  void get(std::vector<T>& v) {
    std::uint64_t n = 0;
    get(n);
    if (n > (std::uint64_t(1) << 34)) throw InputError(m_path + ": corrupt checkpoint");
    v.resize(n);
    m_file.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
    if (!m_file) throw InputError(m_path + ": truncated checkpoint");
  }
  void get(std::string& s) {
    std::uint64_t n = 0;
    get(n);
    if (n > (1u << 20)) throw InputError(m_path + ": corrupt checkpoint");
    s.resize(n);
    m_file.read(s.data(), static_cast<std::streamsize>(n));
    if (!m_file) throw InputError(m_path + ": truncated checkpoint");
  }

 private:
  std::fstream& m_file;
  const std::string& m_path;
};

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
    out.put(s.m_control.controls_pressure());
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
    out.put(extra);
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
    bool pressure_control = true;
    in.get(pressure_control);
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
    in.get(extra);
    if (pair_j.size() != pair_i.size() || pair_xi.size() != pair_i.size() || pair_h.size() != pair_i.size() ||
        stress.size() != 4 || contact_stress.size() != 4)
      throw InputError(path + ": corrupt checkpoint");
    auto forces = g.force;
    auto torques = g.torque;
    s.initialise_derived();
    s.m_control.set_controls_pressure(pressure_control);
    g.force = std::move(forces);
    g.torque = std::move(torques);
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
  {
    std::fstream file(temp, std::ios::out | std::ios::binary | std::ios::trunc);
    if (!file) throw InputError("cannot write checkpoint " + temp);
    Binary out(file, temp);
    file.write(checkpoint_magic, 8);
    CheckpointCodec::save(*this, out, extra);
    file.flush();
    if (!file) throw InputError("cannot write checkpoint " + temp);
  }
  std::filesystem::rename(temp, path);
}

Simulation Simulation::load_checkpoint(const std::string& path, std::vector<std::int64_t>& extra) {
  std::fstream file(path, std::ios::in | std::ios::binary);
  if (!file) throw InputError("cannot open checkpoint " + path);
  char magic[8];
  file.read(magic, 8);
  if (file && std::memcmp(magic, checkpoint_magic, 6) == 0 && std::memcmp(magic, checkpoint_magic, 8) != 0)
    throw InputError(path + ": checkpoint of another gs-sim version (format " + std::string(magic + 6, 2) +
                     ", this one writes " + std::string(checkpoint_magic + 6, 2) +
                     "); it cannot continue bit for bit, restart the run, or start a new one from its last frame");
  if (!file || std::memcmp(magic, checkpoint_magic, 8) != 0) throw InputError(path + ": not a gs-sim checkpoint");
  Binary in(file, path);
  try {
    return CheckpointCodec::load(in, path, extra);
  } catch (const UsageError& e) {  // parameters that do not make a run
    throw InputError(path + ": corrupt checkpoint (" + e.what() + ")");
  }
}

}  // namespace gs::sim
