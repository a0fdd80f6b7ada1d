#include "lammps_import.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "error.hpp"
#include "frame_observables.hpp"
#include "run_parameters.hpp"
#include "lammps_dump.hpp"
#include "trajectory.hpp"
#include "version.hpp"

namespace gs::analyze {

namespace {

/// Where the per-atom quantities are in an atom dump's columns (-1: absent).
struct AtomColumns {
  int id = -1, x = -1, y = -1, z = -1, vx = -1, vy = -1, size = -1, mass = -1, omega = -1, nu = -1;
  /// Image counts: LAMMPS's ix iy, or unwrapped centres xu yu beside x y.
  int ix = -1, iy = -1, xu = -1, yu = -1;
  bool scaled = false;    ///< xs ys: fractions of the cell's vectors
  bool unwrapped = false;  ///< x y are xu yu (or xsu ysu): unwrapped centres, no x y given
  bool diameter = false;  ///< `size` is a diameter, not a radius

  explicit AtomColumns(const DumpSnapshot& s, const std::string& where) {
    auto first_of = [&](std::initializer_list<const char*> names) {
      for (const char* n : names)
        if (int c = s.column(n); c >= 0) return c;
      return -1;
    };
    auto required = [&](std::initializer_list<const char*> names, const char* what) {
      const int c = first_of(names);
      if (c < 0) {
        std::string list;
        for (const char* n : names) list += (list.empty() ? "" : " or ") + std::string(n);
        throw InputError(where + ": no " + what + " column (" + list + ")");
      }
      return c;
    };
    id = required({"id"}, "atom id");
    x = first_of({"x", "xu"});
    y = first_of({"y", "yu"});
    if (x < 0 || y < 0) {
      x = required({"xs", "xsu"}, "x position");
      y = required({"ys", "ysu"}, "y position");
      scaled = true;
    }
    unwrapped = s.columns[x] == "xu" || s.columns[x] == "xsu";
    ix = first_of({"ix"});
    iy = first_of({"iy"});
    if ((ix < 0) != (iy < 0)) throw InputError(where + ": image counts need both ix and iy columns");
    if (!unwrapped) {
      xu = first_of({"xu"});
      yu = first_of({"yu"});
    }
    z = first_of({"z", "zu", "zs", "zsu"});
    vx = required({"vx"}, "velocity");
    vy = required({"vy"}, "velocity");
    size = first_of({"radius"});
    if (size < 0) {
      size = required({"radius", "diameter"}, "grain size");
      diameter = true;
    }
    mass = first_of({"mass"});
    omega = first_of({"omegaz"});
    nu = first_of({"local_solid_fraction"});
  }
};

/// A role of the contact dump (id1, id2, and the force: fn ft in our convention or fx fy, the
/// force on atom id1 from id2, each a sum of columns) and the columns that hold it.
struct ContactColumns {
  int id1 = -1, id2 = -1, fn = -1, ft = -1, overlap = -1;
  std::vector<int> fx, fy;
  /// The dump holds the normal force only (LAMMPS's `compute pair/local dist force`, or fn
  /// without ft): the tangential force is absent and imported as 0, and the run says so.
  bool normal_only = false;

  ContactColumns(const DumpSnapshot& s, const std::string& spec, const std::string& where) {
    std::unordered_map<std::string, std::string> chosen;
    std::stringstream items(spec);
    for (std::string item; std::getline(items, item, ',');) {
      const auto equals = item.find('=');
      const std::string role = item.substr(0, equals);
      if (equals == std::string::npos || equals + 1 == item.size())
        throw UsageError("--contact-columns: '" + item + "' is not ROLE=COLUMN[+COLUMN...]");
      if (role != "id1" && role != "id2" && role != "fn" && role != "ft" && role != "fx" && role != "fy" &&
          role != "overlap" && role != "force")
        throw UsageError("--contact-columns: unknown role '" + role + "' (id1 id2 fn ft fx fy force overlap)");
      chosen[role] = item.substr(equals + 1);
    }
    auto columns_of = [&](const std::string& role, std::initializer_list<const char*> defaults) {
      std::vector<int> out;
      if (auto it = chosen.find(role); it != chosen.end()) {
        std::stringstream terms(it->second);
        for (std::string name; std::getline(terms, name, '+');) {
          const int c = s.column(name);
          if (c < 0) throw InputError(where + ": no column '" + name + "' (--contact-columns " + role + ")");
          out.push_back(c);
        }
        return out;
      }
      for (const char* n : defaults)
        if (int c = s.column(n); c >= 0) return std::vector<int>{c};
      return out;
    };
    auto single = [&](const std::string& role, std::initializer_list<const char*> defaults) {
      const auto c = columns_of(role, defaults);
      if (c.size() > 1) throw UsageError("--contact-columns: " + role + " takes one column, not a sum");
      return c.empty() ? -1 : c[0];
    };
    id1 = single("id1", {"id1", "patom1"});
    id2 = single("id2", {"id2", "patom2"});
    if (id1 < 0 || id2 < 0)
      throw InputError(where + ": no pair ids (columns id1 id2 or patom1 patom2; or --contact-columns id1=...,id2=...)");
    fn = single("fn", {"fn"});
    ft = single("ft", {"ft"});
    fx = columns_of("fx", {"fx"});
    fy = columns_of("fy", {"fy"});
    // pair/local's `force`: the force between the pair, positive repulsive, i.e. f_n.
    if (const int force = single("force", {"force"}); force >= 0 && fn < 0) fn = force;
    overlap = single("overlap", {"overlap"});
    const bool polar = fn >= 0 && ft >= 0, cartesian = !fx.empty() && !fy.empty();
    normal_only = !polar && !cartesian && fn >= 0;
    if (!polar && !cartesian && !normal_only)
      throw InputError(where + ": no contact force (columns fn ft, or fx fy: the force on id1 from id2, or "
                               "the normal force alone: pair/local's force; or --contact-columns fx=...,fy=... "
                               "or force=...)");
    if (polar && cartesian) fx.clear(), fy.clear();  // our own convention first
  }
};

double sum_of(const DumpSnapshot& s, std::size_t row, const std::vector<int>& columns) {
  double v = 0.0;
  for (int c : columns) v += s.at(row, c);
  return v;
}

/// Builds frames from the snapshots of one dump (and its contact dump) in the order they come.
class Importer {
 public:
  Importer(const LammpsImport& o, LammpsDumpReader& atoms) : m_o(o), m_atoms(atoms) {}

  /// Fixes the units and the column map from the first snapshot.
  void start(const DumpSnapshot& s) {
    const std::string where = m_atoms.where(s);
    m_columns.emplace(s, where);
    if (s.rows == 0) throw InputError(where + ": no atoms");
    const AtomColumns& c = *m_columns;
    double size = 0.0, mass = 0.0;
    for (std::size_t r = 0; r < s.rows; ++r) {
      const double radius = c.diameter ? 0.5 * s.at(r, c.size) : s.at(r, c.size);
      if (!(radius > 0) || !std::isfinite(radius))
        throw InputError(where + ": atom id " + show(s.at(r, c.id)) + ": radius " + show(radius) + " is not > 0");
      size += 2 * radius;
      mass += grain_mass(s, r, radius, where);
    }
    m_units.length = std::isfinite(m_o.diameter) ? m_o.diameter : size / static_cast<double>(s.rows);
    m_units.mass = std::isfinite(m_o.mass) ? m_o.mass : mass / static_cast<double>(s.rows);
    m_units.time = std::sqrt(m_units.mass / m_o.pressure);
    m_length = s.xhi - s.xlo;
  }

  const ImportUnits& units() const { return m_units; }
  /// γ̇ in reduced units: the inertial number I = γ̇ √(m/P).
  double reduced_shear_rate() const { return m_o.shear_rate * m_units.time; }

  /// The frame of a snapshot: its clock and cell, then its atoms sorted by id.
  Frame frame(const DumpSnapshot& s) {
    const std::string where = m_atoms.where(s);
    Frame f = clock_and_cell(s, where);
    read_atoms(s, where, f);
    if (m_snapshots == 0) {
      m_ids = f.id;
      m_radius = f.radius;
      m_index.reserve(f.size());  // later snapshots hold the same ids in the same order
      for (std::size_t k = 0; k < f.size(); ++k) m_index[f.id[k] + 1] = static_cast<std::uint32_t>(k);
    } else {
      same_atoms(f, where);
    }
    ++m_snapshots;
    return f;
  }

  /// Adds the contacts of the contact dump's snapshot to the frame of the same step.
  void add_contacts(Frame& f, const DumpSnapshot& s, const std::string& where) {
    if (!m_contact_columns) m_contact_columns.emplace(s, m_o.contact_columns, where);
    const ContactColumns& c = *m_contact_columns;
    if (s.step != f.step)
      throw InputError(where + ": step " + std::to_string(s.step) + " where the atom dump's snapshot has step " +
                       std::to_string(f.step) + " (the two dumps must share their steps)");
    auto find = [&](std::size_t row, int column) {
      const double id = s.at(row, column);
      // An id must be an integer an int64 holds before it is converted (1e44 is not).
      const bool integral = id == std::floor(id) && std::abs(id) < 9.0e18;
      const auto it = integral ? m_index.find(static_cast<std::int64_t>(id)) : m_index.end();
      if (it == m_index.end())
        throw InputError(where + ": entry " + std::to_string(row) + ": atom id " + show(id) +
                         " is not in the atom dump");
      return it->second;
    };
    const double force = m_o.pressure * m_units.length;  // P d
    struct Row { std::uint32_t i, j; double fn, ft, h; };
    std::vector<Row> rows;
    for (std::size_t r = 0; r < s.rows; ++r) {
      const std::uint32_t a = find(r, c.id1), b = find(r, c.id2);
      if (a == b) throw InputError(where + ": entry " + std::to_string(r) + ": atom id " + std::to_string(f.id[a] + 1) + " paired with itself");
      const Vec2 d = f.box.minimum_image(f.position[b] - f.position[a]);
      const double distance = norm(d);
      const double h = c.overlap >= 0 ? s.at(r, c.overlap) / m_units.length : f.radius[a] + f.radius[b] - distance;
      if (!(f.radius[a] + f.radius[b] - distance > 0)) continue;  // a neighbour pair, not touching
      double fn, ft;
      if (c.fn >= 0) {
        fn = s.at(r, c.fn) / force;
        ft = c.normal_only ? 0.0 : s.at(r, c.ft) / force;
      } else {
        // Force on b from a = −(force on a from b); n points from a to b, t = perp(n). Swapping
        // a and b below flips n and t together, so f_n and f_t keep their values.
        const Vec2 on_b = Vec2{sum_of(s, r, c.fx), sum_of(s, r, c.fy)} * (-1.0 / force);
        const Vec2 n = d * (1.0 / distance);
        fn = dot(on_b, n);
        ft = dot(on_b, perp(n));
      }
      if (!std::isfinite(fn) || !std::isfinite(ft) || !std::isfinite(h))
        throw InputError(where + ": entry " + std::to_string(r) + ": force or overlap is not finite");
      rows.push_back({std::min(a, b), std::max(a, b), fn, ft, h});
    }
    std::sort(rows.begin(), rows.end(), [](const Row& u, const Row& v) { return u.i != v.i ? u.i < v.i : u.j < v.j; });
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (k > 0 && rows[k].i == rows[k - 1].i && rows[k].j == rows[k - 1].j)
        throw InputError(where + ": the pair of atom ids " + std::to_string(f.id[rows[k].i] + 1) + " and " +
                         std::to_string(f.id[rows[k].j] + 1) + " is listed twice (dump with newton on)");
      f.contacts.push_back(rows[k].i, rows[k].j, rows[k].fn, rows[k].ft, rows[k].h);
    }
  }

  long snapshots() const { return m_snapshots; }
  /// Whether the contact dump carried the normal force only (known once a contact snapshot
  /// was read, or peeked with contact_columns()).
  bool normal_only() const { return m_contact_columns && m_contact_columns->normal_only; }
  /// Reads the contact dump's columns from its first snapshot, before any frame.
  void contact_columns(const DumpSnapshot& s, const std::string& where) {
    if (!m_contact_columns) m_contact_columns.emplace(s, m_o.contact_columns, where);
  }
  double strain() const { return m_strain; }

 private:
  Frame clock_and_cell(const DumpSnapshot& s, const std::string& where) {
    if (std::abs((s.xhi - s.xlo) - m_length) > 1e-9 * m_length)
      throw InputError(where + ": the cell length changed from " + show(m_length) + " to " + show(s.xhi - s.xlo) +
                       " (a Lees-Edwards cell keeps L; only H follows the pressure)");
    Frame f;
    f.step = s.step;
    if (std::isfinite(s.time))
      f.time = s.time / m_units.time;
    else if (std::isfinite(m_o.timestep))
      f.time = static_cast<double>(s.step) * m_o.timestep / m_units.time;
    else
      throw InputError(where + ": no ITEM: TIME (dump_modify time yes); give --timestep");
    const double height = s.yhi - s.ylo;
    // The strain ∫γ̇ dt = ∫dδ/H, from the tilt, counted from the first snapshot. The tilt is
    // known only up to lattice-equivalents (LAMMPS flips it by ±L past L/2; our offset is kept
    // in [−L/2, L/2)): of the changes between two snapshots that differ by multiples of L, the
    // one nearest what the imposed shear rate gives over their time, γ̇ H Δt, whatever the
    // interval. A change that stays a quarter of L from it cannot be placed: refused.
    if (m_snapshots > 0) {
      const double raw = s.xy - m_tilt, mean_height = 0.5 * (height + m_height);
      const double expected = reduced_shear_rate() * (f.time - m_time) * mean_height;
      const double change = offset_change(raw, expected, m_length);
      if (!std::isfinite(change))
        throw InputError(where + ": the tilt changed by " + show(raw) + " (modulo L = " + show(m_length) +
                         ") in a time " + show((f.time - m_time) * m_units.time) + " where the shear rate " +
                         show(m_o.shear_rate) + " moves it by " + show(expected) +
                         ": snapshots too sparse to follow the cell, or another --shear-rate");
      m_strain += change / mean_height;
    }
    m_tilt = s.xy;
    m_height = height;
    m_time = f.time;
    f.strain = m_strain;
    const double l = m_units.length;
    f.box = Box(m_length / l, height / l, s.xy / l);
    return f;
  }

  /// The atoms in id order, in reduced units, wrapped into the cell.
  void read_atoms(const DumpSnapshot& s, const std::string& where, Frame& f) const {
    const AtomColumns& c = *m_columns;
    const double l = m_units.length, rate = reduced_shear_rate(), velocity = l / m_units.time;
    for (std::size_t r = 0; r < s.rows; ++r) {  // before sorting by them
      const double id = s.at(r, c.id);
      if (!(id >= 1) || id != std::floor(id) || id > 9.0e15)
        throw InputError(where + ": atom id " + show(id) + " is not a positive integer");
    }
    std::vector<std::size_t> order(s.rows);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.at(a, c.id) < s.at(b, c.id); });
    f.position.resize(s.rows);
    f.velocity.resize(s.rows);
    f.angular_velocity.resize(s.rows);
    f.radius.resize(s.rows);
    f.mass.resize(s.rows);
    f.id.resize(s.rows);
    if (c.nu >= 0) f.local_solid_fraction.resize(s.rows);
    const bool images = c.unwrapped || c.ix >= 0 || (c.xu >= 0 && c.yu >= 0);
    if (images) f.image.resize(s.rows);
    const double height = s.yhi - s.ylo;
    for (std::size_t k = 0; k < s.rows; ++k) {
      const std::size_t r = order[k];
      const double id = s.at(r, c.id);
      if (k > 0 && f.id[k - 1] == static_cast<std::int64_t>(id) - 1)
        throw InputError(where + ": atom id " + show(id) + " appears twice");
      f.id[k] = static_cast<std::int64_t>(id) - 1;  // ours count from 0 (export adds the 1 back)
      auto atom = [&] { return where + ": atom id " + show(id); };  // for messages only
      Vec2 p = c.scaled ? Vec2{s.at(r, c.x) * (s.xhi - s.xlo) + s.at(r, c.y) * s.xy, s.at(r, c.y) * height}
                        : Vec2{s.at(r, c.x) - s.xlo, s.at(r, c.y) - s.ylo};
      if (!is_finite(p)) throw InputError(atom() + ": position is not finite");
      Image image;
      if (images) image = lammps_image(s, r, p, atom);
      p = p * (1.0 / l);
      Vec2 v{s.at(r, c.vx) / velocity, s.at(r, c.vy) / velocity};
      const Crossings crossed = f.box.wrap(p);
      v.x -= crossed.y * rate * f.box.height();  // a grain just past the top: Lees-Edwards jump
      if (images) {
        // LAMMPS counts in its lattice b = (xy, H); ours is b = (δ, H), δ = xy − n L.
        const double lattice = std::nearbyint((s.xy - f.box.offset() * l) / (s.xhi - s.xlo));
        if (!(std::abs(lattice) < 1e12))
          throw InputError(where + ": tilt xy = " + show(s.xy) + " is " + show(lattice) + " cell lengths from the cell");
        const auto n = static_cast<std::int64_t>(lattice);
        f.image[k] = {image.x + n * image.y + crossed.x, image.y + crossed.y};
      }
      f.position[k] = p;
      f.velocity[k] = v;
      f.angular_velocity[k] = c.omega >= 0 ? s.at(r, c.omega) * m_units.time : 0.0;
      const double radius = c.diameter ? 0.5 * s.at(r, c.size) : s.at(r, c.size);
      f.radius[k] = radius / l;
      f.mass[k] = grain_mass(s, r, radius, where) / m_units.mass;
      if (c.nu >= 0) f.local_solid_fraction[k] = s.at(r, c.nu);
      if (c.z >= 0 && std::abs(s.at(r, c.z) - s.at(order[0], c.z)) > 1e-6 * l)
        throw InputError(atom() + ": z = " + show(s.at(r, c.z)) + " where the first atom has " +
                         show(s.at(order[0], c.z)) + ": not a 2D dump");
    }
  }

  /// The LAMMPS image counts of row r, whose centre relative to (xlo, ylo) is p: from ix iy,
  /// from xu yu beside x y, or, for unwrapped centres alone, by bringing p into LAMMPS's
  /// parallelogram cell (p is moved there).
  template <class Atom>
  Image lammps_image(const DumpSnapshot& s, std::size_t r, Vec2& p, const Atom& atom) const {
    const AtomColumns& c = *m_columns;
    const double length = s.xhi - s.xlo, height = s.yhi - s.ylo;
    auto count = [&](double value, const char* name) {
      if (!(std::abs(value) < 1e12) || value != std::floor(value))
        throw InputError(atom() + ": image count " + name + " = " + show(value) + " is not an integer");
      return static_cast<std::int64_t>(value);
    };
    if (c.unwrapped) {
      const double iy = std::floor(p.y / height);
      p.y -= iy * height;
      p.x -= iy * s.xy;
      const double ix = std::floor((p.x - p.y * s.xy / height) / length);
      p.x -= ix * length;
      return {count(ix, "from xu"), count(iy, "from yu")};
    }
    if (c.ix >= 0) return {count(s.at(r, c.ix), "ix"), count(s.at(r, c.iy), "iy")};
    const double iy = std::nearbyint((s.at(r, c.yu) - s.at(r, c.y)) / height);
    const double ix = std::nearbyint((s.at(r, c.xu) - s.at(r, c.x) - iy * s.xy) / length);
    return {count(ix, "from xu - x"), count(iy, "from yu - y")};
  }

  /// A later snapshot holds the first one's atoms with their radii.
  void same_atoms(const Frame& f, const std::string& where) const {
    if (f.size() != m_ids.size())
      throw InputError(where + ": " + std::to_string(f.size()) + " atoms where the first snapshot has " +
                       std::to_string(m_ids.size()));
    for (std::size_t k = 0; k < f.size(); ++k) {
      if (f.id[k] != m_ids[k])
        throw InputError(where + ": atom id " + std::to_string(f.id[k] + 1) +
                         " is not among the first snapshot's (atoms must stay the same)");
      if (std::abs(f.radius[k] - m_radius[k]) > 1e-12 * m_radius[k])
        throw InputError(where + ": atom id " + std::to_string(f.id[k] + 1) + ": radius changed from " +
                         show(m_radius[k] * m_units.length) + " to " + show(f.radius[k] * m_units.length));
    }
  }

  /// The mass of row r; `where` names the snapshot.
  double grain_mass(const DumpSnapshot& s, std::size_t r, double radius, const std::string& where) const {
    if (m_columns->mass >= 0) {
      const double m = s.at(r, m_columns->mass);
      if (!(m > 0) || !std::isfinite(m))
        throw InputError(where + ": atom id " + show(s.at(r, m_columns->id)) + ": mass " + show(m) + " is not > 0");
      return m;
    }
    if (!std::isfinite(m_o.density))
      throw InputError(where + ": no mass column; give --density (mass per area: m = density pi r^2)");
    return m_o.density * std::numbers::pi * radius * radius;
  }

  const LammpsImport& m_o;
  LammpsDumpReader& m_atoms;
  std::optional<AtomColumns> m_columns;
  std::optional<ContactColumns> m_contact_columns;
  ImportUnits m_units;
  double m_length = NAN, m_tilt = 0.0, m_height = NAN, m_strain = 0.0, m_time = 0.0;
  long m_snapshots = 0;
  std::vector<std::int64_t> m_ids;
  std::vector<double> m_radius;
  std::unordered_map<std::int64_t, std::uint32_t> m_index;  ///< LAMMPS id → index in the frame
};

}  // namespace

ImportSummary import_lammps(const LammpsImport& o, const std::string& command_line) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) throw UsageError(std::string("--") + name + " must be > 0; got " + show(v));
  };
  positive(o.pressure, "pressure");
  positive(o.shear_rate, "shear-rate");
  for (auto [v, name] : {std::pair{o.density, "density"}, {o.timestep, "timestep"}, {o.diameter, "diameter"}, {o.mass, "mass"}})
    if (!std::isnan(v)) positive(v, name);
  if (!(o.cohesion_number >= 0) || !std::isfinite(o.cohesion_number))
    throw UsageError("--cohesion-number must be >= 0; got " + show(o.cohesion_number));
  refuse_overwriting(o.input, o.output);
  if (!o.contacts.empty()) refuse_overwriting(o.contacts, o.output);
  if (!o.contact_columns.empty() && o.contacts.empty()) throw UsageError("--contact-columns needs --contacts");

  LammpsDumpReader atoms(o.input, "ATOMS");
  std::optional<LammpsDumpReader> contacts;
  if (!o.contacts.empty()) contacts.emplace(o.contacts, "ENTRIES");
  DumpSnapshot snapshot, local;
  if (!atoms.next(snapshot)) throw InputError(o.input + ": no snapshot (not a LAMMPS text dump?)");
  Importer importer(o, atoms);
  importer.start(snapshot);
  // The contact dump's first snapshot tells whether its tangential force is there, which the
  // run's parameters must say before any frame is written.
  bool have_local = false;
  if (contacts) {
    if (!contacts->next(local))
      throw InputError(o.contacts + ": ends at snapshot " + std::to_string(contacts->count()) +
                       " where the atom dump has step " + std::to_string(snapshot.step));
    importer.contact_columns(local, contacts->where(local));
    have_local = true;
  }
  ImportSummary summary;
  summary.units = importer.units();
  summary.grains = snapshot.rows;
  summary.inertial_number = importer.reduced_shear_rate();
  const ImportUnits& u = summary.units;
  const Parameters parameters = {
      {"version", granshear_version},
      {"command_line", command_line},
      {"grains", std::to_string(snapshot.rows)},
      {std::string(key_of(&SimParameters::inertial_number)), show(summary.inertial_number)},
      {std::string(key_of(&SimParameters::cohesion_number)), show(o.cohesion_number)},
      {"imported_from", o.input},
      {"imported_contacts", o.contacts.empty() ? "none" : o.contacts},
      {"import_length_unit", show(u.length)},
      {"import_mass_unit", show(u.mass)},
      {"import_time_unit", show(u.time)},
      {"import_pressure", show(o.pressure)},
      {"import_shear_rate", show(o.shear_rate)},
      {"import_tangential_force", !contacts ? "none" : importer.normal_only() ? "absent" : "present"},
  };
  auto writer = open_writer(o.output, format_for(o.output), parameters);
  double first_time = NAN, last_time = NAN, first_strain = NAN;
  do {
    Frame f = importer.frame(snapshot);
    if (contacts) {
      if (!have_local && !contacts->next(local))
        throw InputError(o.contacts + ": ends at snapshot " + std::to_string(contacts->count()) +
                         " where the atom dump has step " + std::to_string(f.step));
      have_local = false;
      importer.add_contacts(f, local, contacts->where(local));
    }
    try {
      f.validate();
    } catch (const InputError& e) {
      throw InputError(atoms.where(snapshot) + ": " + e.what());
    }
    if (std::isnan(first_time)) first_time = f.time, first_strain = f.strain;
    last_time = f.time;
    writer->write(f);
    if (contacts) writer->write(frame_observables(f, summary.inertial_number));
  } while (atoms.next(snapshot));
  if (contacts && contacts->next(local))
    throw InputError(contacts->where(local) + ": past the atom dump's last snapshot");
  writer->close();
  summary.snapshots = importer.snapshots();
  summary.normal_only = importer.normal_only();
  if (summary.snapshots > 1)
    summary.measured_inertial_number = (importer.strain() - first_strain) / (last_time - first_time);
  return summary;
}

}  // namespace gs::analyze
