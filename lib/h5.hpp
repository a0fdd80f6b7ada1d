// A thin RAII layer over the HDF5 C API: every handle is move-only and every call is checked,
// turning failures into InputError naming the file and object.
#pragma once

#include <hdf5.h>

#include <string>
#include <utility>
#include <vector>

namespace gs::h5 {

/// Owns one hid_t and closes it with the matching H5?close function.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  /// Throws InputError(what) when id < 0 (the HDF5 failure convention).
  Handle(hid_t id, Closer closer, const std::string& what);
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : m_id(std::exchange(o.m_id, H5I_INVALID_HID)), m_closer(o.m_closer) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      m_id = std::exchange(o.m_id, H5I_INVALID_HID);
      m_closer = o.m_closer;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return m_id; }
  explicit operator bool() const { return m_id >= 0; }
  void reset();

 private:
  hid_t m_id = H5I_INVALID_HID;
  Closer m_closer = nullptr;
};

/// Throws InputError(what) when status < 0.
void check(herr_t status, const std::string& what);
/// Silences HDF5's own error printing: errors reach the user once, as our exceptions.
void silence_errors();

Handle create_file(const std::string& path);
Handle open_file(const std::string& path);
Handle create_group(hid_t loc, const std::string& path);
Handle open_group(hid_t loc, const std::string& path);
Handle open_dataset(hid_t loc, const std::string& path);
bool exists(hid_t loc, const std::string& path);

/// Shape of a dataset.
std::vector<hsize_t> shape(hid_t dataset);

/// Rows [start, start + count) of a dataset, the other dimensions whole: the selection in the
/// file and the memory space that receives or gives them.
struct RowSelection {
  Handle file_space, memory_space;
};
RowSelection select_rows(hid_t dataset, hsize_t start, hsize_t count, const std::string& what);

void write_string_attribute(hid_t loc, const std::string& name, const std::string& value);
void write_string_array_attribute(hid_t loc, const std::string& name,
                                  const std::vector<std::string>& values);
void write_int_attribute(hid_t loc, const std::string& name, const std::vector<int>& values);
/// A scalar integer attribute (dataspace H5S_SCALAR, as H5MD's box `dimension`).
void write_int_scalar_attribute(hid_t loc, const std::string& name, int value);
void write_double_scalar_attribute(hid_t loc, const std::string& name, double value);
/// A whole dataset of doubles of shape `dims` (intermediate groups created).
void write_double_dataset(hid_t loc, const std::string& path, const std::vector<hsize_t>& dims, const double* data);
std::string read_string_attribute(hid_t loc, const std::string& name);
std::vector<int> read_int_attribute(hid_t loc, const std::string& name);
/// Names of all attributes of loc, in creation order.
std::vector<std::string> attribute_names(hid_t loc);

}  // namespace gs::h5
