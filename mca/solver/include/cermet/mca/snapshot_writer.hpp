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

 private:
  struct Entry {
    std::string group, label;
    SnapshotClock clock;
    std::size_t automata, cracks;
  };
  void write_xdmf(const std::filesystem::path& xdmf) const;
  std::filesystem::path h5_;
  io::h5::Writer file_;
  std::vector<Entry> entries_;
};

}  // namespace cermet::mca
