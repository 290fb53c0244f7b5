#pragma once
// What a snapshot is labelled with: the value on the time axis that ParaView plays (the bending
// angle for bending scenes, so that the MCA's snapshots and the FE's fields of one scene step
// together; docs/theory/file-contract.md §4), and the scalars written beside it as field data.
#include <string>
#include <utility>
#include <vector>

namespace cermet::mca {

struct SnapshotClock {
  std::string axis = "time_s";  ///< the quantity that the XDMF Time holds, with its unit
  double value = 0;             ///< its value at this snapshot
  /// Field data of the snapshot (name with unit, value), e.g. the exact bending angle.
  std::vector<std::pair<std::string, double>> scalars;
};

}  // namespace cermet::mca
