#pragma once
// Snapshots of the automata as HDF5 + XDMF (Polyvertex grids in a temporal collection) that
// ParaView opens (after Cabana's HDF5ParticleOutput). One HDF5 file holds every snapshot as a
// group; the XDMF file, written at the end, lists them on the scene's time axis (the bending
// angle in degrees for bending scenes, as the FE's fields; simulated time otherwise) with the
// snapshot's scalars as field data. SI units, stated in every array name. Every write is checked
// (cermet/io/hdf5_file.hpp): a full disk ends the run with io::OutputError.
#include <filesystem>
#include <string>
#include <vector>

#include "cermet/io/hdf5_file.hpp"
#include "cermet/mca/snapshot_clock.hpp"
#include "cermet/mca/solver.hpp"

namespace cermet::mca {

class StateStream;

class SnapshotWriter {
 public:
  /// `h5` is created (truncated). Throws io::OutputError if it cannot be.
  explicit SnapshotWriter(std::filesystem::path h5);
  SnapshotWriter(const SnapshotWriter&) = delete;
  SnapshotWriter& operator=(const SnapshotWriter&) = delete;

  /// Writes positions, velocity, stress tensor, σ_int, σ_mean, plastic strain, c, material, phase,
  /// particle id and broken-bond count of every automaton, plus the contact points of broken
  /// bonds (the crack pattern) as a second point set, and flushes the file. `clock` places the
  /// snapshot on the time axis; its scalars become attributes of the group and field data.
  void write(const Solver& solver, const std::string& label, const SnapshotClock& clock);
  /// Closes the HDF5 file (checked) and writes the XDMF index `xdmf` that lists its snapshots.
  void finish(const std::filesystem::path& xdmf);
  int count() const { return int(entries_.size()); }

  /// Saves or loads the record of what was written (checkpoint.hpp): the snapshots and every
  /// group, dataset and attribute call in order.
  void checkpoint_state(StateStream& stream);
  /// After a restart (checkpoint_state() loaded into a writer of a new file): writes again, in
  /// the same order, every recorded group, dataset and attribute, reading the datasets from
  /// `earlier`, the snapshot file the checkpoint kept. Throws io::InputError if it lacks one.
  void copy_earlier(const std::filesystem::path& earlier);

 private:
  struct Entry {
    std::string group, label;
    SnapshotClock clock;
    std::size_t automata, cracks;
    void checkpoint_state(StateStream& stream);
  };
  /// One call made on the file, recorded so that a restarted run can repeat it.
  struct Call {
    enum Kind : std::uint8_t { Group, Dataset, Attribute, Flush } kind = Group;
    std::string path;  ///< group, dataset or the attribute's object
    std::string name;  ///< attribute name
    io::h5::Element element = io::h5::Element::F64;
    std::vector<std::uint64_t> dims;
    double value = 0;  ///< attribute value
    void checkpoint_state(StateStream& stream);
  };
  // Every call on file_ goes through these, which record it (a restart repeats the record).
  void group(const std::string& path);
  template <class T>
  void put(const std::string& path, const std::vector<T>& data,
           const std::vector<std::uint64_t>& dims) {
    file_.write(path, data, dims);
    calls_.push_back({Call::Dataset, path, {}, io::h5::element_of<T>(), dims, 0.0});
  }
  void put_attribute(const std::string& object, const std::string& name, double value);
  void flush();
  std::vector<Call> calls_;
  void write_xdmf(const std::filesystem::path& xdmf) const;
  std::filesystem::path h5_;
  io::h5::Writer file_;
  std::vector<Entry> entries_;
};

}  // namespace cermet::mca
