// NumPy .npz archives: a core::Bundle's f32 and i64 entries as what numpy.load reads (format:
// docs/npz.md). An .npz is a zip archive with one .npy file per array, named NAME.npy; this
// writer stores every entry uncompressed (zip method 0, CRC-32 in the headers) and each .npy is
// format version 1.0: the magic, a little-endian header length, a Python-literal header dict
// {'descr': '<f4', 'fortran_order': False, 'shape': (...), } padded so the data starts on a
// 64-byte boundary, then the values little-endian (written byte by byte: right on big-endian
// hosts too).
//
// The reader accepts stored entries holding .npy 1.0 or 2.0 files of '<f4' or '<i8' in C order,
// and refuses anything else (compressed or encrypted entries, other dtypes, a bad CRC, sizes that
// do not add up) with an rc::Error naming the file and the entry; every size is checked against
// the bytes actually present before anything is allocated.
#pragma once

#include <string>

#include "core/bundle.hpp"

namespace rc::io {

// Bytes of an .npz holding `bundle`'s entries in order; rc::Error for u64 or text entries
// (NumPy has no such array in this format) and for an archive too large for a plain zip (4 GiB).
// Comments are not stored.
std::string format_npz(const core::Bundle& bundle);
void write_npz(const std::string& path, const core::Bundle& bundle);  // io/atomic_file.hpp

// One .npy file (version 1.0) of an f32 or i64 entry: the bytes np.save writes for it.
std::string format_npy(const core::Bundle::Entry& entry, const std::string& name);

// `source` names the bytes in error messages.
core::Bundle parse_npz(const std::string& bytes, const std::string& source);
core::Bundle read_npz(const std::string& path);

}  // namespace rc::io
