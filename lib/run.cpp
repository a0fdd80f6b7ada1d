#include "run.hpp"

#include <charconv>
#include <cmath>

#include "archive.hpp"
#include "error.hpp"

namespace gs {

double numeric_parameter(const Parameters& p, std::string_view key, double fallback) {
  const auto it = p.find(std::string(key));
  if (it == p.end()) return fallback;
  const std::string& text = it->second;
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return fallback;
  return value;
}

double shear_rate_of(const Parameters& p) {
  const double rate = numeric_parameter(p, key_of(&SimParameters::inertial_number), NAN);
  return rate > 0 && std::isfinite(rate) ? rate : NAN;
}

bool tangential_forces_absent(const Parameters& p) {
  const auto it = p.find("import_tangential_force");
  return it != p.end() && it->second == "absent";
}

Run::Run(const std::string& path) : m_reader(open_reader(path)) {
  m_archive = dynamic_cast<const ArchiveReader*>(m_reader.get());
}

std::size_t Run::frame_count() const { return m_archive ? m_archive->frame_count() : 0; }

Frame Run::frame(std::size_t index) const {
  if (!m_archive) throw InputError(source() + ": a stream has no random access to frame " + std::to_string(index));
  if (index >= m_archive->frame_count())
    throw InputError(source() + ": no frame " + std::to_string(index) + " (it has " +
                     std::to_string(m_archive->frame_count()) + ")");
  return m_archive->read_frame(index);
}

std::optional<Frame> Run::first_frame_from(double strain) const {
  if (!m_archive) throw InputError(source() + ": a stream has no random access to its frames");
  const auto& strains = m_archive->frame_strains();
  for (std::size_t k = 0; k < strains.size(); ++k)
    if (strains[k] >= strain) return m_archive->read_frame(k);
  return std::nullopt;
}

std::vector<Observables> Run::all_observables() {
  if (m_archive) return m_archive->observables();
  std::vector<Observables> samples;
  while (auto record = m_reader->next())
    if (auto* o = std::get_if<Observables>(&*record)) samples.push_back(*o);
  return samples;
}

std::optional<Frame> Run::next_frame(double from_strain) {
  while (auto record = m_reader->next())
    if (auto* frame = std::get_if<Frame>(&*record); frame && frame->strain >= from_strain) return std::move(*frame);
  return std::nullopt;
}

}  // namespace gs
