// The HDF5 types of the archive schema's element types, in the file and in memory (shared by the
// archive's writer and reader).
#pragma once

#include <hdf5.h>

#include "schema.hpp"

namespace gs {

inline hid_t file_type(schema::Type t) {
  switch (t) {
    case schema::Type::int64: return H5T_STD_I64LE;
    case schema::Type::float64: return H5T_IEEE_F64LE;
    case schema::Type::uint32: return H5T_STD_U32LE;
  }
  return H5T_IEEE_F64LE;
}

inline hid_t memory_type(schema::Type t) {
  switch (t) {
    case schema::Type::int64: return H5T_NATIVE_INT64;
    case schema::Type::float64: return H5T_NATIVE_DOUBLE;
    case schema::Type::uint32: return H5T_NATIVE_UINT32;
  }
  return H5T_NATIVE_DOUBLE;
}

}  // namespace gs
